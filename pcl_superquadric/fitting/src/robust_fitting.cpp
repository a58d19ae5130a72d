/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The robust mode of SuperquadricFitter: the density filter of the initial inlier weights (on a uniform
 * grid) and expectation-maximisation over a mixture of the radial distances.
 */
#include "fitting_detail.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
constexpr double kSigmaTolerance = 1e-2; // EM stops when the inlier scale changes less than this, relatively
constexpr double kCoarseSigmaChange = 0.05; // EM M-steps use half the points while the scale changes more
constexpr Eigen::Index kMinimumFitPoints = Superquadric::kParameterCount;

/** Points of a cloud bucketed in a uniform grid, for fixed-radius neighbour queries (deterministic). */
class UniformGrid
{
public:
  UniformGrid (const Eigen::Matrix3Xd &points, double cell) : points_ (points), cell_ (cell)
  {
    origin_ = points.rowwise ().minCoeff ();
    const Eigen::Index n = points.cols ();
    std::vector<std::pair<std::uint64_t, int>> keyed (n);
    for (Eigen::Index i = 0; i < n; ++i)
      keyed[i] = {key (cellOf (points.col (i))), static_cast<int> (i)};
    std::sort (keyed.begin (), keyed.end ());
    order_.resize (n);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      order_[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first)
      {
        cell_keys_.push_back (keyed[i].first);
        cell_begin_.push_back (static_cast<int> (i));
      }
    }
    cell_begin_.push_back (static_cast<int> (n));
  }

  /** Number of occupied cells. */
  std::size_t cellCount () const { return cell_keys_.size (); }

  /** Points of occupied cell c, as positions [begin, end) in order(). */
  std::pair<int, int> cellRange (std::size_t c) const { return {cell_begin_[c], cell_begin_[c + 1]}; }

  /** Point indices sorted by cell. */
  const std::vector<int> &order () const { return order_; }

  /** Occupied cells among the 27 around (and including) the cell of point p, as ranges into order(). The
    * three cells along z of each (x, y) column have consecutive keys: one binary search per column. */
  void
  neighbourRanges (const Eigen::Vector3d &p, std::vector<std::pair<int, int>> &ranges) const
  {
    ranges.clear ();
    const Eigen::Vector3i c = cellOf (p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
      {
        const int x = c[0] + dx;
        const int y = c[1] + dy;
        if (x < 0 || y < 0)
          continue;
        const std::uint64_t first = key (Eigen::Vector3i (x, y, std::max (c[2] - 1, 0)));
        const std::uint64_t last = key (Eigen::Vector3i (x, y, c[2] + 1));
        for (auto it = std::lower_bound (cell_keys_.begin (), cell_keys_.end (), first);
             it != cell_keys_.end () && *it <= last; ++it)
        {
          const std::size_t idx = static_cast<std::size_t> (it - cell_keys_.begin ());
          ranges.emplace_back (cell_begin_[idx], cell_begin_[idx + 1]);
        }
      }
  }

  /** Calls visit(j, squared distance) for every other point within \a radius (<= cell) of point i. */
  template <typename Visit>
  void
  forNeighbours (Eigen::Index i, double radius, Visit visit) const
  {
    std::vector<std::pair<int, int>> ranges;
    neighbourRanges (points_.col (i), ranges);
    const double r2 = radius * radius;
    for (const auto &range : ranges)
      for (int pos = range.first; pos < range.second; ++pos)
      {
        const int j = order_[pos];
        if (j == i)
          continue;
        const double d2 = (points_.col (j) - points_.col (i)).squaredNorm ();
        if (d2 <= r2)
          visit (j, d2);
      }
  }

private:
  Eigen::Vector3i
  cellOf (const Eigen::Vector3d &p) const
  {
    const Eigen::Vector3d c = ((p - origin_) / cell_).array ().floor ();
    return c.cwiseMin (double (kMaxCell - 2)).cast<int> ();
  }

  static std::uint64_t
  key (const Eigen::Vector3i &c)
  {
    return (static_cast<std::uint64_t> (c[0]) << 42) | (static_cast<std::uint64_t> (c[1]) << 21) |
           static_cast<std::uint64_t> (c[2]);
  }

  static constexpr int kMaxCell = 1 << 21;
  const Eigen::Matrix3Xd &points_;
  double cell_;
  Eigen::Vector3d origin_;
  std::vector<int> order_;
  std::vector<std::uint64_t> cell_keys_;
  std::vector<int> cell_begin_;
};
} // namespace

/** Initial inlier weights from local density: points on a sampled surface have much closer neighbours than
  * points scattered through the volume. The radius R is twice the lower quartile of the distances to the k-th
  * neighbour (estimated on a strided subset of query points); a point is kept (weight 1) while at least k of
  * its neighbours within R are still kept. The pruning is repeated, so that sparse clusters of outliers, which
  * keep each other alive at first, fall away too. */
std::vector<double>
densityWeights (const Eigen::Matrix3Xd &points)
{
  constexpr int k = 6;
  constexpr int passes = 4;
  constexpr Eigen::Index queries = 256;
  constexpr double radius_factor = 2.0;
  const Eigen::Index n = points.cols ();
  std::vector<double> weights (n, 1.0);
  if (n <= 8 * k)
    return weights;
  // k-th neighbour distance of a strided subset of points, found in a grid whose cell is the mean spacing the
  // points would have if they filled their bounding box: an upper bound for points on a surface. Queries with
  // fewer than k neighbours that close count as "far".
  const Eigen::Vector3d extent = points.rowwise ().maxCoeff () - points.rowwise ().minCoeff ();
  const double box = std::max (extent.prod (), std::pow (extent.maxCoeff (), 3) * 1e-6);
  const double coarse_cell = std::cbrt (box / static_cast<double> (n)) * 2.0;
  if (!(coarse_cell > 0.0) || !std::isfinite (coarse_cell))
    return weights;
  std::vector<double> kth;
  {
    const UniformGrid coarse (points, coarse_cell);
    const Eigen::Index step = std::max<Eigen::Index> (1, n / queries);
    std::vector<double> found;
    for (Eigen::Index q = 0; q < n; q += step)
    {
      found.clear ();
      coarse.forNeighbours (q, coarse_cell, [&] (int, double d2) { found.push_back (d2); });
      if (static_cast<int> (found.size ()) < k)
        kth.push_back (std::numeric_limits<double>::infinity ());
      else
      {
        std::nth_element (found.begin (), found.begin () + (k - 1), found.end ());
        kth.push_back (std::sqrt (found[k - 1]));
      }
    }
  }
  std::nth_element (kth.begin (), kth.begin () + kth.size () / 4, kth.end ());
  const double radius = radius_factor * kth[kth.size () / 4];
  if (!(radius > 0.0) || !std::isfinite (radius))
    return weights;
  // Neighbour lists within the radius, cell by cell (the 27 surrounding cells are looked up once per cell).
  // Each pair is tested once: order() is sorted by cell, so the later cells are the ranges that start after
  // the own cell, and within the own cell the later points.
  const UniformGrid grid (points, radius);
  const double r2 = radius * radius;
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve (static_cast<std::size_t> (16 * n));
  std::vector<std::pair<int, int>> ranges;
  const std::vector<int> &order = grid.order ();
  for (std::size_t c = 0; c < grid.cellCount (); ++c)
  {
    const auto own = grid.cellRange (c);
    grid.neighbourRanges (points.col (order[own.first]), ranges);
    for (int a = own.first; a < own.second; ++a)
    {
      const int i = order[a];
      const Eigen::Vector3d p = points.col (i);
      for (const auto &range : ranges)
      {
        if (range.first < own.first)
          continue;
        for (int b = range.first == own.first ? a + 1 : range.first; b < range.second; ++b)
        {
          const int j = order[b];
          if ((points.col (j) - p).squaredNorm () <= r2)
            pairs.emplace_back (i, j);
        }
      }
    }
  }
  // Flat (compressed) neighbour lists: neighbours of point i are adjacency[start[i] .. start[i + 1]).
  std::vector<int> start (n + 1, 0);
  for (const auto &pair : pairs)
  {
    ++start[pair.first + 1];
    ++start[pair.second + 1];
  }
  std::partial_sum (start.begin (), start.end (), start.begin ());
  std::vector<int> adjacency (start[n]);
  {
    std::vector<int> fill (start.begin (), start.end () - 1);
    for (const auto &pair : pairs)
    {
      adjacency[fill[pair.first]++] = pair.second;
      adjacency[fill[pair.second]++] = pair.first;
    }
  }
  for (int pass = 0; pass < passes; ++pass)
  {
    std::vector<double> next (n, 0.0);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (weights[i] <= 0.0)
        continue;
      int alive = 0;
      for (int e = start[i]; e < start[i + 1]; ++e)
        alive += weights[adjacency[e]] > 0.0;
      next[i] = alive >= k ? 1.0 : 0.0;
    }
    weights.swap (next);
  }
  return weights;
}

/** Columns whose weight is positive. */
Eigen::Matrix3Xd
selectWeighted (const Eigen::Matrix3Xd &points, const std::vector<double> &weights)
{
  Eigen::Index count = 0;
  for (double w : weights)
    count += w > 0.0;
  Eigen::Matrix3Xd out (3, count);
  for (Eigen::Index i = 0, j = 0; i < points.cols (); ++i)
    if (weights[i] > 0.0)
      out.col (j++) = points.col (i);
  return out;
}

/** \brief E-step from precomputed radial distances: posterior inlier probabilities; returns the
  * log-likelihood (0 when \a with_likelihood is false, which saves a logarithm per point). */
double
expectationFromDistances (const std::vector<double> &distance, double sigma, double inlier_ratio,
                          double outlier_density, std::vector<double> &weights, bool with_likelihood)
{
  weights.resize (distance.size ());
  double log_likelihood = 0.0;
  const double norm = inlier_ratio / (sigma * std::sqrt (2.0 * M_PI));
  const double outlier = (1.0 - inlier_ratio) * outlier_density;
  for (std::size_t i = 0; i < distance.size (); ++i)
  {
    const double z = distance[i] / sigma;
    const double inlier = norm * std::exp (-0.5 * z * z);
    weights[i] = inlier / (inlier + outlier);
    if (with_likelihood)
      log_likelihood += std::log (inlier + outlier);
  }
  return log_likelihood;
}

/** Expectation-maximisation over a mixture of the radial distances: inliers ~ N(0, sigma^2), outliers uniform
  * over the cloud's extent. Alternates posterior inlier weights with weighted Levenberg-Marquardt, starting
  * from the given weights. */
EmOutcome
robustRefine (const Eigen::Matrix3Xd &points, std::vector<double> weights, const Superquadric &initial,
              FitCost cost, FitMode mode, const Bounds &bounds, int rounds, int lm_iterations, double tolerance)
{
  EmOutcome out;
  out.lm.model = initial;
  int iterations = 0;
  const Eigen::Vector3d extent = points.rowwise ().maxCoeff () - points.rowwise ().minCoeff ();
  out.outlier_density = 1.0 / std::max (extent.norm (), 1e-9);
  const Eigen::Index n = points.cols ();
  // Start from a robust scale of the initial model's distances over the initially weighted points (median
  // absolute distance), not from a least-squares fit to them: those may still hold many outliers.
  {
    const std::vector<double> distance = radialDistances (points, initial);
    std::vector<double> kept;
    double wsum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (weights[i] > kNegligibleWeight)
      {
        kept.push_back (distance[i]);
        wsum += weights[i];
      }
    if (kept.empty ())
      kept = distance;
    std::nth_element (kept.begin (), kept.begin () + kept.size () / 2, kept.end ());
    out.sigma = std::max (1.4826 * kept[kept.size () / 2], 1e-6);
    out.inlier_ratio = std::clamp (wsum / n, 0.05, 0.99);
    expectationFromDistances (distance, out.sigma, out.inlier_ratio, out.outlier_density, weights);
  }
  double previous_sigma = 0.0;
  // The inlier scale never grows: from the density-filtered start, the mixture may only sharpen. (Letting it
  // grow lets a superquadric bloated by outliers "explain" everything as noise.)
  double sigma_cap = out.sigma;
  // Coarse to fine: while the inlier scale is still moving fast (and always in the first round), the M-step
  // runs on every other point; once it settles, on all of them. The E-step always covers all points.
  const Eigen::Index half = n / 2;
  const bool coarse_possible = half >= 4 * kMinimumFitPoints;
  Eigen::Matrix3Xd coarse_points;
  if (coarse_possible)
    coarse_points = points (Eigen::all, Eigen::seqN (0, half, 2));
  std::vector<double> coarse_weights (coarse_possible ? half : 0);
  bool coarse = coarse_possible;
  for (int round = 0; round < std::max (rounds, 1); ++round)
  {
    if (coarse)
    {
      for (Eigen::Index i = 0; i < half; ++i)
        coarse_weights[i] = weights[2 * i];
      out.lm = levenbergMarquardt (coarse_points, &coarse_weights, out.lm.model, cost, mode, bounds,
                                   lm_iterations, tolerance);
    }
    else
      out.lm = levenbergMarquardt (points, &weights, out.lm.model, cost, mode, bounds, lm_iterations, tolerance);
    iterations += out.lm.iterations;
    const std::vector<double> distance = radialDistances (points, out.lm.model);
    double num = 0.0, den = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      num += weights[i] * distance[i] * distance[i];
      den += weights[i];
    }
    out.sigma = std::min (sigma_cap, std::max (std::sqrt (num / std::max (den, 1e-12)), 1e-6));
    sigma_cap = out.sigma;
    const double change = std::abs (out.sigma - previous_sigma);
    const bool last = round + 1 >= std::max (rounds, 1) || (change <= kSigmaTolerance * out.sigma && !coarse);
    // Only the final log-likelihood is reported: skip its per-point logarithm in the other rounds.
    const double log_likelihood = expectationFromDistances (distance, out.sigma, out.inlier_ratio,
                                                            out.outlier_density, weights, last);
    double wsum = 0.0;
    for (double w : weights)
      wsum += w;
    out.inlier_ratio = std::clamp (wsum / n, 0.05, 0.99);
    if (last)
    {
      out.log_likelihood = log_likelihood;
      break;
    }
    coarse = coarse && (round == 0 || change > kCoarseSigmaChange * out.sigma);
    previous_sigma = out.sigma;
  }
  out.lm.iterations = iterations;
  out.weights = std::move (weights);
  return out;
}

} // namespace detail
} // namespace superquadric
} // namespace pcl

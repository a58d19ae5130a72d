/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/common/math_utils.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl
{
namespace superquadric
{
namespace
{
using Vec11 = Eigen::Matrix<double, 11, 1>;
using Mat11 = Eigen::Matrix<double, 11, 11>;

constexpr int kPoseFirst = 5; // index of tx in the parameter layout
constexpr double kNegligibleWeight = 1e-4; // points weighted less are skipped by the least-squares passes
constexpr Eigen::Index kRobustSubsample = 3000; // robust mode: EM runs on this many points, then polishes on all
constexpr double kSigmaTolerance = 1e-2; // EM stops when the inlier scale changes less than this, relatively
constexpr double kCoarseSigmaChange = 0.05; // EM M-steps use half the points while the scale changes more
constexpr Eigen::Index kMinimumFitPoints = Superquadric::kParameterCount;

/** Rotation exp([w]x). */
Eigen::Matrix3d
expMap (const Eigen::Vector3d &w)
{
  const double angle = w.norm ();
  if (angle < 1e-300)
    return Eigen::Matrix3d::Identity ();
  return Eigen::AngleAxisd (angle, w / angle).toRotationMatrix ();
}

/** \brief Per-model constants of the residual and distance computations, computed once per pass over the
  * points instead of once per point (logs of the sizes, reciprocals of the exponents, the world-to-local
  * transform). */
struct ModelConstants
{
  explicit ModelConstants (const Superquadric &model)
    : rotation (model.getRotation ())
    , world_to_local (model.getRotation ().transpose ())
    , translation (model.getTranslation ())
    , size (model.getSize ())
    , log_size (model.getSize ().array ().log ())
    , e1 (model.getEpsilon1 ())
    , e2 (model.getEpsilon2 ())
    , two_over_e1 (2.0 / e1)
    , two_over_e2 (2.0 / e2)
    , e2_over_e1 (e2 / e1)
    , half_e1 (0.5 * e1)
    , volume_factor (std::sqrt (size.prod ()))
    , min_size (size.minCoeff ())
    , inv_two_size (size.cwiseInverse () * 0.5)
    , dlogf_dsize (-two_over_e2 / size[0], -two_over_e2 / size[1], -two_over_e1 / size[2])
  {}

  /** World point to the local frame. */
  Eigen::Vector3d
  toLocal (const Eigen::Vector3d &world) const
  {
    return world_to_local * (world - translation);
  }

  Eigen::Matrix3d rotation;
  Eigen::Matrix3d world_to_local;
  Eigen::Vector3d translation;
  Eigen::Vector3d size;
  Eigen::Vector3d log_size;
  double e1, e2;
  double two_over_e1, two_over_e2, e2_over_e1, half_e1;
  double volume_factor; // sqrt (a1 a2 a3), the Solina-Bajcsy volume weight
  double min_size;
  Eigen::Vector3d inv_two_size; // 1 / (2 a_k): d sqrt (a1 a2 a3) / d a_k, relative
  Eigen::Vector3d dlogf_dsize; // -2 / (e2 a1), -2 / (e2 a2), -2 / (e1 a3): factors of d log F / d a_k
};

/** \brief r F^(-e1/2) at a local point of norm r with log F = \a log_f: the distance from the centre to the
  * surface along the ray through the point. Computed as r exp(-e1/2 log F) (one exponential), falling back to
  * exp(log r - e1/2 log F) where the factor alone would overflow (points extremely close to the centre). */
inline double
surfaceRadius (double r, double log_f, double half_e1)
{
  const double exponent = -half_e1 * log_f;
  return exponent < 700.0 ? r * std::exp (exponent) : std::exp (std::log (r) + exponent);
}

/** \brief Unsigned radial Euclidean distance |p - c| |1 - F^(-e1/2)| of a world point (as
  * Superquadric::radialDistance, with the per-model constants precomputed). */
inline double
radialDistance (const ModelConstants &c, const Eigen::Vector3d &world)
{
  const Eigen::Vector3d p = c.toLocal (world);
  const double r = p.norm ();
  if (r == 0.0)
    return c.min_size;
  const double lx = safeLogAbs (p.x ()) - c.log_size[0];
  const double ly = safeLogAbs (p.y ()) - c.log_size[1];
  const double lz = safeLogAbs (p.z ()) - c.log_size[2];
  const double log_s = logSumExp (c.two_over_e2 * lx, c.two_over_e2 * ly);
  const double log_f = logSumExp (c.e2_over_e1 * log_s, c.two_over_e1 * lz);
  return std::abs (r - surfaceRadius (r, log_f, c.half_e1));
}

/** \brief Residual of one point under \a cost and, when \a gradient is given, its derivatives with respect to
  * [a1 a2 a3 e1 e2 tx ty tz wx wy wz] (rotation vector w in the local frame, at w = 0). */
double
residualAndGradient (const Eigen::Vector3d &point, const ModelConstants &c, FitCost cost, Vec11 *gradient)
{
  const double e1 = c.e1;
  const Eigen::Vector3d p = c.toLocal (point);

  // Clamp coordinates away from zero, keeping their sign, so that logs and 1/x stay finite.
  Eigen::Vector3d pc;
  for (int k = 0; k < 3; ++k)
    pc[k] = std::abs (p[k]) < kTinyMagnitude ? (p[k] < 0.0 ? -kTinyMagnitude : kTinyMagnitude) : p[k];

  const double lx = std::log (std::abs (pc.x ())) - c.log_size[0];
  const double ly = std::log (std::abs (pc.y ())) - c.log_size[1];
  const double lz = std::log (std::abs (pc.z ())) - c.log_size[2];
  const double log_a = c.two_over_e2 * lx;
  const double log_b = c.two_over_e2 * ly;
  // log-sum-exp, keeping the softmax weights for the derivatives
  const double ratio_ab = std::exp (-std::abs (log_a - log_b));
  const double log_s = std::max (log_a, log_b) + std::log1p (ratio_ab);
  const double log_t = c.e2_over_e1 * log_s;
  const double log_c = c.two_over_e1 * lz;
  const double ratio_tc = std::exp (-std::abs (log_t - log_c));
  const double log_f = std::max (log_t, log_c) + std::log1p (ratio_tc);

  double residual = 0.0;
  double d_res_d_logf = 0.0; // d residual / d log F
  double direct_e1 = 0.0; // explicit dependence of the residual on e1, besides through log F
  double direct_size = 0.0; // explicit dependence on a_k is direct_size / (2 a_k)
  double direct_p = 0.0; // explicit dependence on the local point is direct_p * p

  if (cost == FitCost::SOLINA_BAJCSY)
  {
    const double vol = c.volume_factor;
    const double vol_g = vol * std::exp (e1 * log_f); // sqrt (a1 a2 a3) F^e1
    residual = vol_g - vol;
    if (!gradient)
      return residual;
    d_res_d_logf = vol_g * e1;
    direct_e1 = vol_g * log_f; // d/d e1 of F^e1 at fixed F
    direct_size = residual;
  }
  else
  {
    const double r = p.norm ();
    if (r < kTinyMagnitude)
    {
      // At the centre the radial direction is undefined: distance to the nearest surface point along an axis.
      residual = -c.min_size;
      if (gradient)
        gradient->setZero ();
      return residual;
    }
    const double h = surfaceRadius (r, log_f, c.half_e1); // r F^(-e1/2)
    residual = r - h;
    if (!gradient && cost == FitCost::RADIAL_DISTANCE)
      return residual;
    d_res_d_logf = c.half_e1 * h;
    direct_e1 = 0.5 * h * log_f;
    // d(r - h)/dp at fixed F: p/r - h p/r^2
    direct_p = (1.0 - h / r) / r;
  }

  // Derivatives of log F through the two softmax (log-sum-exp) weights.
  const double w_hi_ab = 1.0 / (1.0 + ratio_ab);
  const double w_a = log_a >= log_b ? w_hi_ab : 1.0 - w_hi_ab;
  const double w_b = 1.0 - w_a;
  const double w_hi_tc = 1.0 / (1.0 + ratio_tc);
  const double w_t = log_t >= log_c ? w_hi_tc : 1.0 - w_hi_tc;
  const double w_c = 1.0 - w_t;
  const double k_t = w_t * c.e2_over_e1; // d log F / d log S
  const double inv_e1 = 1.0 / e1;
  // e1: log T = (e2/e1) log S, log C = 2 lz / e1
  const double dlogf_de1 = -(w_t * log_t + w_c * log_c) * inv_e1;
  // e2: d log S / d e2 = -(w_a log A + w_b log B) / e2 ; d log T / d e2 = (e2/e1) dlogS + log S / e1
  const double dlogf_de2 = w_t * (log_s - (w_a * log_a + w_b * log_b)) * inv_e1;

  double cosine = 1.0;
  if (cost == FitCost::APPROXIMATE_DISTANCE)
  {
    // (wx / x, wy / y, wz / z), with wx, wy, wz the shares of the coordinates in log F, is e1 / 2 times the
    // gradient of log F: along the normal.
    const Eigen::Vector3d m (w_t * w_a / pc.x (), w_t * w_b / pc.y (), w_c / pc.z ());
    const double m_norm = m.norm ();
    if (m_norm > 0.0 && std::isfinite (m_norm))
      residual = approximateDistanceLocal (p, residual, m / m_norm, c.size, e1, c.e2, cosine);
    if (!gradient)
      return residual;
  }

  const double kx = d_res_d_logf * k_t * w_a; // d residual / d log A
  const double ky = d_res_d_logf * k_t * w_b;
  const double kz = d_res_d_logf * w_c;
  Vec11 &g = *gradient;
  g[0] = direct_size * c.inv_two_size[0] + kx * c.dlogf_dsize[0];
  g[1] = direct_size * c.inv_two_size[1] + ky * c.dlogf_dsize[1];
  g[2] = direct_size * c.inv_two_size[2] + kz * c.dlogf_dsize[2];
  g[3] = direct_e1 + d_res_d_logf * dlogf_de1;
  g[4] = d_res_d_logf * dlogf_de2;
  // d residual / d local point
  const Eigen::Vector3d g_p (direct_p * p.x () + kx * c.two_over_e2 / pc.x (),
                             direct_p * p.y () + ky * c.two_over_e2 / pc.y (),
                             direct_p * p.z () + kz * c.two_over_e1 / pc.z ());
  // p = R^T (x - t): d/dt = -R g_p ; rotation R = R0 exp([w]x): dp/dw = [p]x, so d/dw = g_p x p.
  g.segment<3> (kPoseFirst) = -(c.rotation * g_p);
  g.segment<3> (kPoseFirst + 3) = g_p.cross (p);
  // APPROXIMATE_DISTANCE: Gauss-Newton with the radial gradient times the cosine, the gradient of the
  // tangent-plane distance without the cosine's own derivative (which multiplies a residual that vanishes at
  // the fit); the residual it goes with agrees with that distance to first order on smooth stretches.
  if (cost == FitCost::APPROXIMATE_DISTANCE)
    g *= cosine;
  return residual;
}

/** Everything the Levenberg-Marquardt loop needs about one parameter set. */
struct Evaluation
{
  double cost {0.0};
  Mat11 jtj {Mat11::Zero ()};
  Vec11 jtr {Vec11::Zero ()};
};

/** \brief Accumulates the weighted normal equations J^T W J and J^T W r block by block. The gradients of a
  * block of points are stored parameter by parameter (contiguous over the points), so that each of the 66
  * distinct entries of J^T W J is one vectorised dot product per block instead of a scalar update per point. */
class NormalEquations
{
public:
  /** Adds one point: gradient \a g, residual \a r, weight \a w. */
  void
  add (const Vec11 &g, double r, double w)
  {
    gradients_.row (fill_) = g.transpose ();
    weighted_.row (fill_) = w * g.transpose ();
    residuals_[fill_] = r;
    if (++fill_ == kBlock)
      flush ();
  }

  /** Adds the pending points and returns the full symmetric J^T W J and J^T W r. */
  void
  finish (Mat11 &jtj, Vec11 &jtr)
  {
    if (fill_ > 0)
    {
      gradients_.bottomRows (kBlock - fill_).setZero ();
      weighted_.bottomRows (kBlock - fill_).setZero ();
      residuals_.tail (kBlock - fill_).setZero ();
      flush ();
    }
    jtj_.triangularView<Eigen::StrictlyUpper> () = jtj_.transpose ();
    jtj = jtj_;
    jtr = jtr_;
  }

private:
  static constexpr int kBlock = 32;

  void
  flush ()
  {
    for (int col = 0; col < 11; ++col)
    {
      for (int row = col; row < 11; ++row)
        jtj_ (row, col) += gradients_.col (row).dot (weighted_.col (col));
      jtr_[col] += weighted_.col (col).dot (residuals_);
    }
    fill_ = 0;
  }

  Eigen::Matrix<double, kBlock, 11> gradients_;
  Eigen::Matrix<double, kBlock, 11> weighted_; // gradients times the point weights
  Eigen::Matrix<double, kBlock, 1> residuals_;
  Mat11 jtj_ {Mat11::Zero ()}; // lower triangle until finish ()
  Vec11 jtr_ {Vec11::Zero ()};
  int fill_ {0};
};

/** What a fit seen from one side adds to the distances of its points (on the normalised points): the depth prior,
  * inactive unless the options ask for it. */
struct ViewPriors
{
  DepthPrior depth;

  bool
  active () const
  {
    return depth.active ();
  }
};

Evaluation
evaluate (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model,
          FitCost cost, bool with_jacobian, const ViewPriors *prior)
{
  Evaluation ev;
  Vec11 g;
  const ModelConstants constants (model);
  NormalEquations normal;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
  {
    const double w = weights ? (*weights)[i] : 1.0;
    if (w <= kNegligibleWeight)
      continue;
    const double r = residualAndGradient (points.col (i), constants, cost, with_jacobian ? &g : nullptr);
    ev.cost += w * r * r;
    if (with_jacobian)
      normal.add (g, r, w);
  }
  // The priors are never combined with weights (robust mode has none: viewPriorsFor), so they count every point.
  if (prior && prior->depth.active ())
  {
    const double r = prior->depth.residual (model, static_cast<double> (points.cols ()), with_jacobian ? &g : nullptr);
    ev.cost += r * r;
    if (with_jacobian)
      normal.add (g, r, 1.0);
  }
  if (with_jacobian)
    normal.finish (ev.jtj, ev.jtr);
  return ev;
}

struct Bounds
{
  double min_size;
  double max_size;
  double min_epsilon;
  double max_epsilon;
};

Superquadric
applyStep (const Superquadric &model, const Vec11 &step, const Bounds &bounds, bool shape_active)
{
  Superquadric next = model;
  next.setTranslation (model.getTranslation () + step.segment<3> (kPoseFirst));
  next.setRotation (model.getRotation () * expMap (step.tail<3> ()));
  if (!shape_active)
    return next;
  Eigen::Vector3d size = model.getSize () + step.head<3> ();
  for (int k = 0; k < 3; ++k)
    size[k] = std::clamp (size[k], bounds.min_size, bounds.max_size);
  next.setSize (size);
  next.setShape (std::clamp (model.getEpsilon1 () + step[3], bounds.min_epsilon, bounds.max_epsilon),
                 std::clamp (model.getEpsilon2 () + step[4], bounds.min_epsilon, bounds.max_epsilon));
  return next;
}

struct LmOutcome
{
  Superquadric model;
  double cost {0.0};
  int iterations {0};
  bool converged {false};
};

LmOutcome
levenbergMarquardt (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, Superquadric model,
                    FitCost cost, FitMode mode, const Bounds &bounds, int max_iterations, double tolerance,
                    const ViewPriors *prior = nullptr)
{
  const int first = mode == FitMode::POSE_ONLY ? kPoseFirst : 0;
  const int n = Superquadric::kParameterCount - first;
  LmOutcome out;
  Evaluation current = evaluate (points, weights, model, cost, true, prior);
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it)
  {
    out.iterations = it + 1;
    const Eigen::MatrixXd jtj = current.jtj.bottomRightCorner (n, n);
    const Eigen::VectorXd jtr = current.jtr.tail (n);
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt)
    {
      Eigen::MatrixXd damped = jtj;
      for (int k = 0; k < n; ++k)
        damped (k, k) += lambda * std::max (jtj (k, k), 1e-12);
      const Eigen::LDLT<Eigen::MatrixXd> solver (damped);
      Eigen::VectorXd delta = solver.solve (-jtr);
      if (!delta.allFinite ())
      {
        lambda *= 10.0;
        continue;
      }
      // Decrease predicted by the linearised model: cost(delta) ~ cost + 2 g'delta + delta' H delta.
      const double predicted = -2.0 * jtr.dot (delta) - delta.dot (jtj * delta);
      if (predicted <= tolerance * std::max (current.cost, 1e-30))
      {
        out.converged = true;
        out.model = model;
        out.cost = current.cost;
        return out;
      }
      Vec11 step = Vec11::Zero ();
      step.tail (n) = delta;
      const Superquadric candidate = applyStep (model, step, bounds, first == 0);
      Evaluation trial = evaluate (points, weights, candidate, cost, true, prior);
      if (std::isfinite (trial.cost) && trial.cost <= current.cost)
      {
        const double decrease = current.cost - trial.cost;
        model = candidate;
        current = trial;
        lambda = std::max (lambda * 0.3, 1e-9);
        accepted = true;
        if (decrease <= tolerance * std::max (current.cost, 1e-30))
        {
          out.converged = true;
          out.model = model;
          out.cost = current.cost;
          return out;
        }
      }
      else
        lambda *= 10.0;
    }
    if (!accepted)
    {
      // No step decreases the cost: a (local) minimum within the numerical precision.
      out.converged = true;
      break;
    }
  }
  out.model = model;
  out.cost = current.cost;
  return out;
}

/** Deterministic subsample of at most \a count columns (evenly strided). */
Eigen::Matrix3Xd
subsample (const Eigen::Matrix3Xd &points, Eigen::Index count)
{
  if (points.cols () <= count)
    return points;
  Eigen::Matrix3Xd out (3, count);
  const double stride = static_cast<double> (points.cols ()) / static_cast<double> (count);
  for (Eigen::Index i = 0; i < count; ++i)
    out.col (i) = points.col (static_cast<Eigen::Index> (i * stride));
  return out;
}

/** \brief Weighted root-mean-square of precomputed distances (unit weights when \a weights is null). */
double
weightedRms (const std::vector<double> &distance, const std::vector<double> *weights)
{
  double sum = 0.0;
  double wsum = 0.0;
  for (std::size_t i = 0; i < distance.size (); ++i)
  {
    const double w = weights ? (*weights)[i] : 1.0;
    sum += w * distance[i] * distance[i];
    wsum += w;
  }
  return wsum > 0.0 ? std::sqrt (sum / wsum) : 0.0;
}

/** \brief Radial distances of all points to a model. */
std::vector<double>
radialDistances (const Eigen::Matrix3Xd &points, const Superquadric &model)
{
  const ModelConstants constants (model);
  std::vector<double> distance (points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    distance[i] = radialDistance (constants, points.col (i));
  return distance;
}

double
weightedRmsDistance (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model)
{
  return weightedRms (radialDistances (points, model), weights);
}

/** RMS distance by which restarts are compared: the approximate Euclidean distance when that is the cost (the
  * radial one overstates the distance near the ends of elongated parts, and so favours bloated superquadrics),
  * else the radial distance (the Solina-Bajcsy cost favours small superquadrics). */
double
restartScore (const Eigen::Matrix3Xd &points, const Superquadric &model, FitCost cost, const ViewPriors &prior)
{
  double rms = 0.0;
  if (cost != FitCost::APPROXIMATE_DISTANCE)
    rms = weightedRmsDistance (points, nullptr, model);
  else
  {
    std::vector<double> distance (points.cols ());
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      distance[i] = model.approximateDistance (points.col (i));
    rms = weightedRms (distance, nullptr);
  }
  if (!prior.active ())
    return rms;
  // The priors' cost per point, in the same squared units: the score stays an RMS.
  const double count = static_cast<double> (points.cols ());
  const double r = prior.depth.residual (model, count);
  return std::sqrt (rms * rms + r * r / count);
}

/** The view priors of a fit on normalised points (ViewPriors), each inactive unless the options ask for it and
  * allow it (a distance cost, the full mode, not robust). */
ViewPriors
viewPriorsFor (const Eigen::Matrix3Xd &normalised, const Eigen::Vector3d &centre, double scale,
               const FitOptions &options)
{
  ViewPriors priors;
  if (options.robust || options.mode != FitMode::FULL || options.cost == FitCost::SOLINA_BAJCSY)
    return priors;
  if (options.depth_prior_weight > 0.0)
    priors.depth = DepthPrior (normalised, (options.view_point - centre) / scale, options.depth_prior_ratio,
                               options.depth_prior_weight);
  return priors;
}

Superquadric
normalise (const Superquadric &model, const Eigen::Vector3d &centre, double scale)
{
  Superquadric out = model;
  out.setSize (model.getSize () / scale);
  out.setTranslation ((model.getTranslation () - centre) / scale);
  return out;
}

Superquadric
denormalise (const Superquadric &model, const Eigen::Vector3d &centre, double scale)
{
  Superquadric out = model;
  out.setSize (model.getSize () * scale);
  out.setTranslation (model.getTranslation () * scale + centre);
  return out;
}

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

/** Outcome of the robust expectation-maximisation. */
struct EmOutcome
{
  LmOutcome lm;
  std::vector<double> weights;
  double log_likelihood {-std::numeric_limits<double>::infinity ()};
  double sigma {0.0};
  double inlier_ratio {0.5};
  double outlier_density {1.0};
};

/** \brief E-step from precomputed radial distances: posterior inlier probabilities; returns the
  * log-likelihood (0 when \a with_likelihood is false, which saves a logarithm per point). */
double
expectationFromDistances (const std::vector<double> &distance, double sigma, double inlier_ratio,
                          double outlier_density, std::vector<double> &weights, bool with_likelihood = true)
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

} // namespace

double
pointResidual (const Eigen::Vector3d &point, const Superquadric &model, FitCost cost, Vec11 &gradient)
{
  return residualAndGradient (point, ModelConstants (model), cost, &gradient);
}

Superquadric
SuperquadricFitter::initialEstimate (const Eigen::Matrix3Xd &points, int z_axis)
{
  const Eigen::Vector3d centroid = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centroid;
  const Eigen::Matrix3d scatter = centred * centred.transpose () / std::max<double> (1.0, points.cols ());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (scatter);
  Eigen::Matrix3d axes = eig.eigenvectors (); // columns sorted by increasing eigenvalue
  // Local z along the chosen principal axis; x, y along the other two, right-handed.
  const int zi = std::clamp (z_axis, 0, 2);
  const int xi = (zi + 1) % 3;
  const int yi = (zi + 2) % 3;
  Eigen::Matrix3d rotation;
  rotation.col (0) = axes.col (xi);
  rotation.col (1) = axes.col (yi);
  rotation.col (2) = rotation.col (0).cross (rotation.col (1));
  // Half extents and mid-range along the axes.
  const Eigen::Matrix3Xd local = rotation.transpose () * centred;
  const Eigen::Vector3d lo = local.rowwise ().minCoeff ();
  const Eigen::Vector3d hi = local.rowwise ().maxCoeff ();
  Eigen::Vector3d size = 0.5 * (hi - lo);
  const double floor = std::max (1e-12, 1e-3 * size.maxCoeff ());
  size = size.cwiseMax (floor);
  const Eigen::Vector3d centre = centroid + rotation * (0.5 * (hi + lo));
  return Superquadric (size, 1.0, 1.0, centre, rotation);
}

Superquadric
SuperquadricFitter::oneSidedEstimate (const Eigen::Matrix3Xd &points, int z_axis, bool depth_from_curvature)
{
  Superquadric estimate = initialEstimate (points, z_axis);
  if (points.cols () < 6)
    return estimate;
  const Eigen::Vector3d centroid = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (centred * centred.transpose ());
  const Eigen::Vector3d normal = eig.eigenvectors ().col (0); // smallest spread: the line of sight, roughly
  const Eigen::VectorXd h = normal.transpose () * centred;
  const Eigen::VectorXd u = eig.eigenvectors ().col (1).transpose () * centred;
  const Eigen::VectorXd w = eig.eigenvectors ().col (2).transpose () * centred;
  // Height field h = c0 + k_u u^2 + k_w w^2: the solid lies on the side the surface's rim bends to.
  Eigen::MatrixXd design (points.cols (), 3);
  design.col (0).setOnes ();
  design.col (1) = u.array ().square ().matrix ();
  design.col (2) = w.array ().square ().matrix ();
  const Eigen::Vector3d k = design.colPivHouseholderQr ().solve (h);
  if (!k.allFinite () || k[1] + k[2] == 0.0)
    return estimate;
  const double side = k[1] + k[2] > 0.0 ? 1.0 : -1.0;
  const double half_u = 0.5 * (u.maxCoeff () - u.minCoeff ());
  const double half_h = 0.5 * (h.maxCoeff () - h.minCoeff ());
  double depth = half_u;
  if (depth_from_curvature)
  {
    const double radius = std::abs (k[1]) > 0.0 ? 0.5 / std::abs (k[1]) : 3.0 * half_u;
    depth = std::clamp (radius, std::max (half_h, 0.3 * half_u), 3.0 * half_u);
  }
  // The local axis closest to the line of sight takes the depth.
  const Eigen::Matrix3d rotation = estimate.getRotation ();
  Eigen::Index axis = 0;
  (rotation.transpose () * normal).cwiseAbs ().maxCoeff (&axis);
  Eigen::Vector3d size = estimate.getSize ();
  size[axis] = std::max (size[axis], depth);
  estimate.setSize (size);
  // The front of the surface (its extreme on the side away from the solid) is the solid's pole.
  const double front = side > 0.0 ? h.minCoeff () : h.maxCoeff ();
  const Eigen::Vector3d translation = estimate.getTranslation ();
  const double current = normal.dot (translation - centroid);
  estimate.setTranslation (translation + normal * (front + side * size[axis] - current));
  return estimate;
}

/** A normalised starting superquadric brought inside the fit's bounds (exponents, and sizes relative to the
  * points' RMS radius of 1). */
static Superquadric
withinBounds (Superquadric model, const FitOptions &options)
{
  model.setShape (std::clamp (model.getEpsilon1 (), options.min_epsilon, options.max_epsilon),
                  std::clamp (model.getEpsilon2 (), options.min_epsilon, options.max_epsilon));
  model.setSize (model.getSize ().cwiseMax (options.min_size_fraction).cwiseMin (options.max_size_factor));
  return model;
}

/** Empty when the options are usable; otherwise why not. */
static std::string
invalidOptions (const FitOptions &options)
{
  if (!(options.min_epsilon > 0.0) || !(options.max_epsilon >= options.min_epsilon) ||
      !std::isfinite (options.max_epsilon))
    return "invalid fit options: need 0 < min_epsilon <= max_epsilon";
  if (!(options.min_size_fraction > 0.0) || !(options.max_size_factor > options.min_size_fraction) ||
      !std::isfinite (options.max_size_factor))
    return "invalid fit options: need 0 < min_size_fraction < max_size_factor";
  if (!(options.restart_volume_tolerance >= 0.0) || !std::isfinite (options.restart_volume_tolerance))
    return "invalid fit options: need restart_volume_tolerance >= 0";
  if (!(options.depth_prior_weight >= 0.0) || !(options.depth_prior_weight <= kMaxFitDepthPriorWeight) ||
      !(options.depth_prior_ratio > 0.0) || !std::isfinite (options.depth_prior_ratio) ||
      !options.view_point.allFinite ())
    return "invalid fit options: need depth_prior_weight in [0, 1e6], depth_prior_ratio > 0 and a finite view_point";
  return {};
}

/** Empty when the points can support a solid; otherwise why not. */
static std::string
degeneracy (const Eigen::Matrix3Xd &points, int minimum)
{
  if (points.cols () < minimum)
    return "need at least " + std::to_string (minimum) + " points, got " + std::to_string (points.cols ());
  if (!points.allFinite ())
    return "the points contain NaN or Inf";
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centre;
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> (centred * centred.transpose () / points.cols ()).eigenvalues ();
  if (!(ev[2] > 0.0))
    return "all points coincide";
  const double rel = 1e-10; // relative to the largest spread; far below any sensor noise
  if (ev[1] <= rel * ev[2])
    return "the points are collinear";
  if (ev[0] <= rel * ev[2])
    return "the points are coplanar";
  return {};
}

FitResult
SuperquadricFitter::fit (const Eigen::Matrix3Xd &points) const
{
  return fitRestarting (points, nullptr);
}

FitResult
SuperquadricFitter::fitWithRestarts (const Eigen::Matrix3Xd &points, const Superquadric &initial) const
{
  if (!options_.restarts || !initial.isValid ())
    return fit (points, initial); // the warm start (or its message)
  return fitRestarting (points, &initial);
}

FitResult
SuperquadricFitter::fitRestarting (const Eigen::Matrix3Xd &points, const Superquadric *initial) const
{
  FitResult result;
  result.message = invalidOptions (options_);
  if (result.message.empty ())
    result.message = degeneracy (points, kMinimumPoints);
  if (!result.message.empty ())
    return result;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const double scale = std::sqrt ((points.colwise () - centre).squaredNorm () / points.cols ());
  const Eigen::Matrix3Xd normalised = (points.colwise () - centre) / scale;
  const Bounds bounds {options_.min_size_fraction, options_.max_size_factor, options_.min_epsilon, options_.max_epsilon};

  // Restarts: each principal-axis assignment of the local z axis, a few iterations on a subsample (of the
  // density-filtered points in robust mode).
  Eigen::Matrix3Xd support = normalised;
  std::vector<double> density;
  if (options_.robust)
  {
    density = densityWeights (subsample (normalised, kRobustSubsample));
    support = selectWeighted (subsample (normalised, kRobustSubsample), density);
    if (support.cols () < kMinimumPoints)
      support = normalised;
  }
  // Robust restarts look at more points: with outliers left after the density filter, 256 can mislead.
  const Eigen::Matrix3Xd coarse = subsample (support, options_.robust ? 512 : 256);
  const ViewPriors prior = viewPriorsFor (normalised, centre, scale, options_);
  Superquadric best = initialEstimate (support, 2);
  if (options_.restarts)
  {
    std::vector<Superquadric> starts;
    for (int axis = 0; axis < 3; ++axis)
      starts.push_back (initialEstimate (support, axis));
    if (initial)
      starts.push_back (withinBounds (normalise (*initial, centre, scale), options_));
    // The solid behind a surface seen from one side, its axis along the surface's largest spread (an elongated
    // part seen from the side): round, and as deep as the surface's curvature says. (Measured on the figurines'
    // ground-truth regions, the other axis assignments and rounder ends add nothing.)
    if (options_.one_sided_restarts && !options_.robust) // robust mode: outliers mislead the surface's side
      for (const bool from_curvature : {false, true})
      {
        Superquadric start = oneSidedEstimate (support, 2, from_curvature);
        start.setShape (0.5, 1.0);
        starts.push_back (start);
      }
    std::vector<std::pair<double, Superquadric>> outcomes; // (score, model), lower score is better
    for (Superquadric &start : starts)
      start = prior.depth.withinCap (start, options_.min_size_fraction);
    for (const Superquadric &start : starts)
    {
      if (options_.robust)
      {
        // Robust restarts are scored by the mixture likelihood: a superquadric bloated by outliers explains
        // the surface points badly and scores low.
        const EmOutcome em = robustRefine (coarse, std::vector<double> (coarse.cols (), 1.0), start, options_.cost,
                                           FitMode::FULL, bounds, 4, 5, options_.tolerance);
        result.iterations += em.lm.iterations;
        outcomes.emplace_back (-em.log_likelihood, em.lm.model);
      }
      else
      {
        const LmOutcome trial =
            levenbergMarquardt (coarse, nullptr, start, options_.cost, FitMode::FULL, bounds, 15, options_.tolerance,
                                &prior);
        result.iterations += trial.iterations;
        outcomes.emplace_back (restartScore (coarse, trial.model, options_.cost, prior), trial.model);
      }
    }
    double best_score = std::numeric_limits<double>::infinity ();
    for (const auto &outcome : outcomes)
      if (outcome.first < best_score)
      {
        best_score = outcome.first;
        best = outcome.second;
      }
    // Equally good restarts: the smallest solid (the likelihood is not a distance; robust mode keeps the best).
    if (!options_.robust && std::isfinite (best_score))
      for (const auto &outcome : outcomes)
        if (outcome.first <= best_score * (1.0 + options_.restart_volume_tolerance) &&
            outcome.second.volume () < best.volume ())
          best = outcome.second;
  }
  FitResult out = fitFrom (points, denormalise (best, centre, scale), options_.robust ? &density : nullptr);
  out.iterations += result.iterations;
  return out;
}

FitResult
SuperquadricFitter::fit (const Eigen::Matrix3Xd &points, const Superquadric &initial) const
{
  return fitFrom (points, initial, nullptr);
}

FitResult
SuperquadricFitter::fitFrom (const Eigen::Matrix3Xd &points, const Superquadric &initial,
                             const std::vector<double> *density) const
{
  FitResult result;
  result.model = initial;
  const int needed = options_.mode == FitMode::POSE_ONLY ? 6 : kMinimumPoints;
  result.message = invalidOptions (options_);
  if (result.message.empty ())
    result.message = degeneracy (points, needed);
  if (result.message.empty () && !initial.isValid ())
    result.message = "the initial superquadric is invalid";
  if (!result.message.empty ())
    return result;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  double scale = std::sqrt ((points.colwise () - centre).squaredNorm () / points.cols ());
  if (!(scale > 0.0) || !std::isfinite (scale))
    return result;
  if (options_.mode == FitMode::POSE_ONLY)
    scale = std::max (scale, initial.getSize ().maxCoeff ()); // keep the fixed size well conditioned
  const Eigen::Matrix3Xd normalised = (points.colwise () - centre) / scale;
  const Bounds fit_bounds {options_.min_size_fraction, options_.max_size_factor, options_.min_epsilon,
                           options_.max_epsilon};

  Superquadric model = normalise (initial, centre, scale);
  if (options_.mode == FitMode::FULL)
    model = withinBounds (model, options_);

  LmOutcome lm;
  std::vector<double> weights;
  std::vector<double> final_distance; // robust mode: radial distances of all points to the final model
  if (options_.robust)
  {
    // EM on a deterministic subsample, then one E-step and a weighted polish on all points.
    const Eigen::Matrix3Xd sample = subsample (normalised, kRobustSubsample);
    EmOutcome em = robustRefine (sample, density ? *density : densityWeights (sample), model, options_.cost,
                                 options_.mode, fit_bounds, options_.robust_rounds, 5, options_.tolerance);
    expectationFromDistances (radialDistances (normalised, em.lm.model), em.sigma, em.inlier_ratio,
                              em.outlier_density, weights);
    lm = levenbergMarquardt (normalised, &weights, em.lm.model, options_.cost, options_.mode, fit_bounds, 10,
                             options_.tolerance);
    lm.iterations += em.lm.iterations;
    final_distance = radialDistances (normalised, lm.model);
    expectationFromDistances (final_distance, em.sigma, em.inlier_ratio, em.outlier_density, weights);
    result.inlier_probability = weights;
  }
  else
  {
    const ViewPriors prior = viewPriorsFor (normalised, centre, scale, options_);
    model = prior.depth.withinCap (model, options_.min_size_fraction);
    lm = levenbergMarquardt (normalised, nullptr, model, options_.cost, options_.mode, fit_bounds,
                             options_.max_iterations, options_.tolerance, &prior);
  }
  result.iterations = lm.iterations;

  result.model = denormalise (lm.model, centre, scale);
  result.converged = lm.converged;
  result.success = result.model.isValid ();
  const double unit = options_.cost == FitCost::SOLINA_BAJCSY ? scale * scale * scale : scale * scale;
  result.cost = lm.cost * unit;
  result.rms_distance = (options_.robust ? weightedRms (final_distance, &weights)
                                         : weightedRmsDistance (normalised, nullptr, lm.model)) * scale;
  return result;
}

} // namespace superquadric
} // namespace pcl

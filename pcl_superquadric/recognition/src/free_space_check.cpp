/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/free_space_check.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Cells per grid axis are kept below 2^20 each way, so that three cell indices pack into one 64-bit key. */
constexpr double kSmallestCell = 4.0 / static_cast<double> (1 << 20);
constexpr std::int64_t kCellOffset = std::int64_t (1) << 20;

std::int64_t
cellKey (std::int64_t x, std::int64_t y, std::int64_t z)
{
  return ((x + kCellOffset) << 42) | ((y + kCellOffset) << 21) | (z + kCellOffset);
}

/** Squared distance between two unit directions, summed in float in the order of a k-d tree's L2 metric. */
float
squaredChord (const Eigen::Vector3f &a, const Eigen::Vector3f &b)
{
  float result = 0.0f;
  for (int i = 0; i < 3; ++i)
  {
    const float diff = a[i] - b[i];
    result += diff * diff;
  }
  return result;
}
} // namespace

bool
FreeSpaceCheck::setObservation (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &origin, std::string &error)
{
  ready_ = false;
  range_.clear ();
  direction_.clear ();
  cells_.clear ();
  cell_range_.clear ();
  spacing_ = 0.0;
  if (!origin.allFinite ())
  {
    error = "the sensor origin is not finite";
    return false;
  }
  origin_ = origin;
  pcl::PointCloud<pcl::PointXYZ>::Ptr directions (new pcl::PointCloud<pcl::PointXYZ>);
  directions->reserve (points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i)
  {
    const Eigen::Vector3d ray = points.col (i) - origin;
    const double r = ray.norm ();
    if (!points.col (i).allFinite () || !(r > 0.0) || !std::isfinite (r))
      continue;
    const Eigen::Vector3d u = ray / r;
    directions->push_back (pcl::PointXYZ (static_cast<float> (u.x ()), static_cast<float> (u.y ()),
                                          static_cast<float> (u.z ())));
    range_.push_back (static_cast<float> (r));
  }
  if (directions->size () < 2)
  {
    error = "fewer than 2 finite points away from the sensor origin";
    range_.clear ();
    return false;
  }
  // Angular spacing: the median nearest-neighbour chord (= angle for small angles) over a strided subset.
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setSortedResults (true);
  tree.setInputCloud (directions);
  const std::size_t n = directions->size ();
  const std::size_t stride = std::max<std::size_t> (1, n / 4000);
  std::vector<double> positive;
  std::vector<int> index (2);
  std::vector<float> sqr (2);
  for (std::size_t i = 0; i < n; i += stride)
    if (tree.nearestKSearch ((*directions)[i], 2, index, sqr) == 2 && sqr[1] > 0.0f)
      positive.push_back (std::sqrt (static_cast<double> (sqr[1])));
  if (positive.empty ())
  {
    error = "every point lies on one ray from the sensor origin";
    range_.clear ();
    return false;
  }
  std::nth_element (positive.begin (), positive.begin () + positive.size () / 2, positive.end ());
  spacing_ = positive[positive.size () / 2];
  direction_.reserve (n);
  for (const pcl::PointXYZ &d : *directions)
    direction_.push_back (d.getVector3fMap ());
  buildGrid ();
  ready_ = true;
  return true;
}

void
FreeSpaceCheck::setAngularTolerance (double spacings)
{
  tolerance_ = spacings;
  if (!direction_.empty ())
    buildGrid ();
}

std::int64_t
FreeSpaceCheck::cellOf (float coordinate) const
{
  return static_cast<std::int64_t> (std::floor (static_cast<double> (coordinate) / cell_));
}

void
FreeSpaceCheck::buildGrid ()
{
  // As wide as the farthest ray a query uses (2 x the tolerance: the range spread's neighbours).
  const double reach = 2.0 * tolerance_ * spacing_;
  cell_ = std::isfinite (reach) ? std::max (reach, kSmallestCell) : 2.0;
  cells_.clear ();
  cells_.reserve (direction_.size ());
  for (std::size_t i = 0; i < direction_.size (); ++i)
  {
    const Eigen::Vector3f &d = direction_[i];
    cells_.emplace_back (cellKey (cellOf (d.x ()), cellOf (d.y ()), cellOf (d.z ())), static_cast<int> (i));
  }
  std::sort (cells_.begin (), cells_.end ());
  cell_range_.clear ();
  for (std::size_t begin = 0, end = 0; begin < cells_.size (); begin = end)
  {
    for (end = begin + 1; end < cells_.size () && cells_[end].first == cells_[begin].first; ++end)
      ;
    cell_range_.emplace (cells_[begin].first, std::make_pair (begin, end));
  }
}

FreeSpaceCounts
FreeSpaceCheck::evaluate (const std::vector<SurfaceSample> &samples, double margin) const
{
  FreeSpaceCounts counts;
  if (!ready_)
  {
    counts.no_data = samples.size ();
    return counts;
  }
  const double max_chord = tolerance_ * spacing_;
  const std::size_t k = static_cast<std::size_t> (std::max (1, neighbours_));
  // The cells are at least 2 x max_chord wide (buildGrid, redone when the tolerance changes), so every ray a query
  // uses lies in its own cell or one next to it.
  std::vector<std::pair<float, int>> nearest; // the k nearest rays within 2 x max_chord: (squared chord, index)
  nearest.reserve (k + 1);
  for (const SurfaceSample &s : samples)
  {
    const Eigen::Vector3d ray = s.point - origin_;
    const double r = ray.norm ();
    if (!(r > 0.0) || !std::isfinite (r))
    {
      ++counts.no_data;
      continue;
    }
    const Eigen::Vector3d u = ray / r;
    if (!(-u.dot (s.normal) >= min_facing_cosine_))
    {
      ++counts.back_facing;
      continue;
    }
    const Eigen::Vector3f q = u.cast<float> ();
    const std::int64_t cx = cellOf (q.x ()), cy = cellOf (q.y ()), cz = cellOf (q.z ());
    nearest.clear ();
    for (std::int64_t x = cx - 1; x <= cx + 1; ++x)
      for (std::int64_t y = cy - 1; y <= cy + 1; ++y)
        for (std::int64_t z = cz - 1; z <= cz + 1; ++z)
        {
          const auto cell = cell_range_.find (cellKey (x, y, z));
          if (cell == cell_range_.end ())
            continue;
          for (std::size_t c = cell->second.first; c < cell->second.second; ++c)
          {
            const int point = cells_[c].second;
            const float sqr = squaredChord (q, direction_[static_cast<std::size_t> (point)]);
            if (!(std::sqrt (static_cast<double> (sqr)) <= 2.0 * max_chord))
              continue;
            const std::pair<float, int> candidate (sqr, point);
            if (nearest.size () == k && !(candidate < nearest.back ()))
              continue;
            nearest.insert (std::upper_bound (nearest.begin (), nearest.end (), candidate), candidate);
            if (nearest.size () > k)
              nearest.pop_back ();
          }
        }
    if (nearest.empty () || std::sqrt (static_cast<double> (nearest.front ().first)) > max_chord)
    {
      ++counts.no_data;
      continue;
    }
    const double seen = range_[static_cast<std::size_t> (nearest.front ().second)];
    double low = seen, high = seen;
    for (std::size_t i = 1; i < nearest.size (); ++i)
    {
      low = std::min (low, static_cast<double> (range_[static_cast<std::size_t> (nearest[i].second)]));
      high = std::max (high, static_cast<double> (range_[static_cast<std::size_t> (nearest[i].second)]));
    }
    const double local = std::max (margin, high - low);
    if (seen > r + local)
      ++counts.violating;
    else if (seen < r - local)
      ++counts.occluded;
    else
      ++counts.explained;
  }
  return counts;
}

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/free_space_check.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
bool
FreeSpaceCheck::setObservation (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &origin, std::string &error)
{
  ready_ = false;
  range_.clear ();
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
  tree_.setSortedResults (true);
  tree_.setInputCloud (directions);
  // Angular spacing: the median nearest-neighbour chord (= angle for small angles) over a strided subset.
  const std::size_t n = directions->size ();
  const std::size_t stride = std::max<std::size_t> (1, n / 4000);
  std::vector<double> positive;
  std::vector<int> index (2);
  std::vector<float> sqr (2);
  for (std::size_t i = 0; i < n; i += stride)
    if (tree_.nearestKSearch ((*directions)[i], 2, index, sqr) == 2 && sqr[1] > 0.0f)
      positive.push_back (std::sqrt (static_cast<double> (sqr[1])));
  if (positive.empty ())
  {
    error = "every point lies on one ray from the sensor origin";
    range_.clear ();
    return false;
  }
  std::nth_element (positive.begin (), positive.begin () + positive.size () / 2, positive.end ());
  spacing_ = positive[positive.size () / 2];
  ready_ = true;
  return true;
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
  const int k = std::max (1, neighbours_);
  std::vector<int> index (k);
  std::vector<float> sqr (k);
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
    const pcl::PointXYZ q (static_cast<float> (u.x ()), static_cast<float> (u.y ()), static_cast<float> (u.z ()));
    const int found = tree_.nearestKSearch (q, k, index, sqr);
    if (found < 1 || std::sqrt (static_cast<double> (sqr[0])) > max_chord)
    {
      ++counts.no_data;
      continue;
    }
    const double seen = range_[index[0]];
    double low = seen, high = seen;
    for (int i = 1; i < found && std::sqrt (static_cast<double> (sqr[i])) <= 2.0 * max_chord; ++i)
    {
      low = std::min (low, static_cast<double> (range_[index[i]]));
      high = std::max (high, static_cast<double> (range_[index[i]]));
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

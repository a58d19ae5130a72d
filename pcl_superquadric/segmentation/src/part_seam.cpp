/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/part_seam.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace pcl
{
namespace superquadric
{
namespace
{
bool
finite (const pcl::PointXYZL &p)
{
  return std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z);
}

/** Calls visit (i, j) for every pair of finite, labelled (non-zero) image neighbours, pixel j right of or below
  * pixel i. */
template <typename Visit>
void
forEachNeighbourPair (const pcl::PointCloud<pcl::PointXYZL> &cloud, Visit visit)
{
  const std::size_t w = cloud.width, h = cloud.height;
  for (std::size_t v = 0; v < h; ++v)
    for (std::size_t u = 0; u < w; ++u)
    {
      const std::size_t i = v * w + u;
      const pcl::PointXYZL &p = cloud[i];
      if (p.label == 0 || !finite (p))
        continue;
      for (const std::size_t j : {u + 1 < w ? i + 1 : i, v + 1 < h ? i + w : i})
        if (j != i && cloud[j].label != 0 && finite (cloud[j]))
          visit (i, j);
    }
}

/** The touching image-neighbour pairs of one pair of labels: (pixel of label_a, pixel of label_b). */
using Contacts = std::vector<std::pair<std::size_t, std::size_t>>;

/** A plane through the points of one label within a window around a pixel: centroid and unit normal facing the
  * sensor; points = 0 where fewer than 3 points (no plane). */
struct LocalPlane
{
  Eigen::Vector3d centroid {Eigen::Vector3d::Zero ()};
  Eigen::Vector3d normal {Eigen::Vector3d::Zero ()};
  int points {0};
};

LocalPlane
localPlane (const pcl::PointCloud<pcl::PointXYZL> &cloud, std::size_t pixel, int band,
            const Eigen::Vector3d &view_point)
{
  const long w = static_cast<long> (cloud.width), h = static_cast<long> (cloud.height);
  const long u0 = static_cast<long> (pixel) % w, v0 = static_cast<long> (pixel) / w;
  const std::uint32_t label = cloud[pixel].label;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero ();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero ();
  LocalPlane plane;
  for (long v = std::max (0L, v0 - band); v <= std::min (h - 1, v0 + band); ++v)
    for (long u = std::max (0L, u0 - band); u <= std::min (w - 1, u0 + band); ++u)
    {
      const pcl::PointXYZL &p = cloud[static_cast<std::size_t> (v * w + u)];
      if (p.label != label || !finite (p))
        continue;
      const Eigen::Vector3d x = p.getVector3fMap ().cast<double> ();
      sum += x;
      second += x * x.transpose ();
      ++plane.points;
    }
  if (plane.points < 3)
  {
    plane.points = 0;
    return plane;
  }
  plane.centroid = sum / plane.points;
  const Eigen::Matrix3d covariance = second / plane.points - plane.centroid * plane.centroid.transpose ();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (covariance);
  plane.normal = solver.eigenvectors ().col (0);
  if (plane.normal.dot (view_point - plane.centroid) < 0.0)
    plane.normal = -plane.normal;
  return plane;
}

/** Signed fold (degrees) between two local planes, a's and b's: 2 asin (s / 2), s = (n_a - n_b) . (c_a - c_b)
  * / |c_a - c_b|; NaN when undefined. */
double
foldBetween (const LocalPlane &a, const LocalPlane &b)
{
  const Eigen::Vector3d d = a.centroid - b.centroid;
  if (a.points == 0 || b.points == 0 || !(d.norm () > 0.0))
    return std::numeric_limits<double>::quiet_NaN ();
  const double s = (a.normal - b.normal).dot (d.normalized ());
  return 2.0 * std::asin (std::clamp (s / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}
} // namespace

double
medianNeighbourSpacing (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  std::vector<double> d;
  if (cloud.isOrganized ())
    forEachNeighbourPair (cloud, [&] (std::size_t i, std::size_t j) {
      if (cloud[i].label == cloud[j].label)
        d.push_back ((cloud[i].getVector3fMap () - cloud[j].getVector3fMap ()).norm ());
    });
  if (d.empty ())
    return 0.0;
  auto mid = d.begin () + static_cast<std::ptrdiff_t> (d.size () / 2);
  std::nth_element (d.begin (), mid, d.end ());
  return *mid;
}

bool
findPartSeams (const pcl::PointCloud<pcl::PointXYZL> &cloud, double max_gap, int band, std::vector<PartSeam> &seams,
               std::string &error)
{
  seams.clear ();
  if (!cloud.isOrganized () || cloud.height < 2)
  {
    error = "part seams need an organized (range image) cloud; this one is " + std::to_string (cloud.width) + " x " +
            std::to_string (cloud.height);
    return false;
  }
  if (!(max_gap > 0.0) || !std::isfinite (max_gap) || band < 1)
  {
    error = "invalid seam options (the gap must be finite and > 0, the band >= 1 pixel)";
    return false;
  }
  const Eigen::Vector3d view_point = cloud.sensor_origin_.head<3> ().cast<double> ();
  if (!view_point.allFinite ())
  {
    error = "the cloud's sensor origin (VIEWPOINT) is not finite";
    return false;
  }

  std::map<std::pair<std::uint32_t, std::uint32_t>, Contacts> contacts;
  forEachNeighbourPair (cloud, [&] (std::size_t i, std::size_t j) {
    const pcl::PointXYZL &p = cloud[i], &q = cloud[j];
    if (q.label == p.label || !((p.getVector3fMap () - q.getVector3fMap ()).norm () <= max_gap))
      return;
    if (p.label < q.label)
      contacts[{p.label, q.label}].emplace_back (i, j);
    else
      contacts[{q.label, p.label}].emplace_back (j, i);
  });

  // Each boundary pixel's local plane once (a pixel may touch several neighbours across the boundary).
  std::map<std::size_t, LocalPlane> planes;
  const auto planeAt = [&] (std::size_t pixel) -> const LocalPlane & {
    auto it = planes.find (pixel);
    if (it == planes.end ())
      it = planes.emplace (pixel, localPlane (cloud, pixel, band, view_point)).first;
    return it->second;
  };
  for (const auto &entry : contacts)
  {
    PartSeam seam;
    seam.label_a = entry.first.first;
    seam.label_b = entry.first.second;
    seam.contacts = static_cast<int> (entry.second.size ());
    std::vector<double> folds;
    for (const auto &contact : entry.second)
    {
      const double fold = foldBetween (planeAt (contact.first), planeAt (contact.second));
      if (std::isfinite (fold))
        folds.push_back (fold);
    }
    seam.measured = static_cast<int> (folds.size ());
    if (!folds.empty ())
    {
      auto mid = folds.begin () + static_cast<std::ptrdiff_t> (folds.size () / 2);
      std::nth_element (folds.begin (), mid, folds.end ());
      seam.fold_deg = *mid;
    }
    seams.push_back (seam);
  }
  return true;
}

} // namespace superquadric
} // namespace pcl

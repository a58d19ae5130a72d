/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/surface_sampling.h>

#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief What the sensor saw along the rays to a set of surface samples facing it. */
struct FreeSpaceCounts
{
  /** \brief The sensor saw farther than the sample by more than the margin: the sample lies in space seen to be empty.
    */
  std::size_t violating {0};
  /** \brief The sensor saw the sample's range within the margin. */
  std::size_t explained {0};
  /** \brief The sensor saw something nearer by more than the margin: the sample may be hidden behind it. */
  std::size_t occluded {0};
  /** \brief No observed point along the ray (a hole, a shadow, or outside the image). */
  std::size_t no_data {0};
  /** \brief Samples not facing the sensor (not counted above). */
  std::size_t back_facing {0};

  /** \brief Samples with an observation along their ray. */
  std::size_t observed () const { return violating + explained + occluded; }
  /** \brief violating / observed (0 when nothing was observed). */
  double violatingFraction () const
  {
    return observed () > 0 ? static_cast<double> (violating) / static_cast<double> (observed ()) : 0.0;
  }
};

/** \brief Free-space reasoning over one range image: a surface that a hypothesis puts where the sensor looked
  * through it (it saw something farther along the same ray) contradicts the data, whatever else fits.
  *
  * The observation is the set of measured points and the sensor origin. For each surface sample facing the sensor
  * the observed point whose ray is nearest the sample's ray (over the unit ray directions, so no camera model is
  * needed and unorganized clouds work too) is compared with the sample's range, when that ray lies within the
  * angular tolerance (in units of the observation's own angular point spacing, estimated from nearest-neighbour
  * ray angles). The margin is given per query, in the cloud's units. Const queries may run concurrently.
  *
  * The rays are looked up in a uniform grid over the unit directions whose cells are as wide as the farthest ray
  * a query uses (twice the angular tolerance; a hash from cell to rays): a query reads the 27 cells around its
  * own, so its cost does not grow with the image, and it finds exactly the rays a nearest-neighbour search over all
  * of them would (ties in distance go to the lower point index).
  */
class FreeSpaceCheck
{
public:
  /** \brief Set the observation.
    * \param[in] points measured points (3 x N, the cloud's frame; non-finite columns are skipped)
    * \param[in] origin the sensor origin in the same frame (a PCD's VIEWPOINT, PointCloud::sensor_origin_)
    * \param[out] error why it failed: fewer than 2 finite points away from the origin
    * \return true when the observation is usable
    */
  bool
  setObservation (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &origin, std::string &error);

  /** \brief Set the observation from a cloud: its points and its sensor origin (\c sensor_origin_, a PCD's
    * VIEWPOINT); NaN points are skipped, so an organized range image can be given as it is.
    * \param[in] cloud the measured points (any point type with x, y, z)
    * \param[out] error why it failed (see the other overload)
    * \return true when the observation is usable
    */
  template <typename PointT>
  bool
  setObservation (const pcl::PointCloud<PointT> &cloud, std::string &error)
  {
    Eigen::Matrix3Xd points (3, cloud.size ());
    for (std::size_t i = 0; i < cloud.size (); ++i)
      points.col (static_cast<Eigen::Index> (i)) = cloud[i].getVector3fMap ().template cast<double> ();
    return setObservation (points, cloud.sensor_origin_.template head<3> ().template cast<double> (), error);
  }

  /** \brief True after a successful setObservation(). */
  bool isReady () const { return ready_; }

  /** \brief The sensor origin of the observation. */
  const Eigen::Vector3d &getOrigin () const { return origin_; }

  /** \brief The observation's angular point spacing (radians): the median angle between a ray and its nearest
    * neighbour's, over an evenly strided subset of at most 4000 rays. */
  double getAngularSpacing () const { return spacing_; }

  /** \brief Set the angular tolerance, in units of the angular spacing (default 1.5); with an observation set, its
    * ray grid is redone for the new tolerance. */
  void
  setAngularTolerance (double spacings);
  /** \brief Get the angular tolerance, in units of the angular spacing. */
  double getAngularTolerance () const { return tolerance_; }

  /** \brief Set how many image rays around a sample's ray give the local range spread (default 9: a pixel and
    * its 8 neighbours). */
  void setNeighbours (int count) { neighbours_ = count; }
  /** \brief Get the number of image rays of the local range spread. */
  int getNeighbours () const { return neighbours_; }

  /** \brief Set the smallest cosine between a sample's outward normal and its direction to the sensor for it to
    * count as facing the sensor (default 0.5: silhouettes, where a ray grazes the surface, are left out). */
  void setMinFacingCosine (double cosine) { min_facing_cosine_ = cosine; }
  /** \brief Get the smallest facing cosine. */
  double getMinFacingCosine () const { return min_facing_cosine_; }

  /** \brief Count what the sensor saw along the rays to the samples facing it.
    *
    * The range seen along a sample's ray is that of the nearest image ray; the margin there is the larger of
    * \a margin and the spread (largest minus smallest range) of the image rays around it (the nearest
    * getNeighbours() within the angular tolerance), so the sensor's own noise and depth steps, and silhouettes,
    * where the rays around see both the object and what lies behind it, are never taken for free space.
    * \param[in] samples surface points with outward unit normals, in the observation's frame
    * \param[in] margin least range difference (cloud units, >= 0) for a sample to count as violating or occluded
    */
  FreeSpaceCounts
  evaluate (const std::vector<SurfaceSample> &samples, double margin) const;

private:
  /** \brief Sort the rays into grid cells as wide as the farthest ray a query uses. */
  void
  buildGrid ();
  /** \brief The grid cell of a unit direction, one coordinate. */
  std::int64_t
  cellOf (float coordinate) const;

  bool ready_ {false};
  Eigen::Vector3d origin_ {Eigen::Vector3d::Zero ()};
  double spacing_ {0.0};
  double tolerance_ {1.5};
  double min_facing_cosine_ {0.5};
  int neighbours_ {9};
  std::vector<Eigen::Vector3f> direction_; // per observed point: its unit ray direction
  std::vector<float> range_;               // per observed point: its range from the origin
  double cell_ {1.0};                      // grid cell width (chord between unit directions)
  std::vector<std::pair<std::int64_t, int>> cells_; // (cell key, point index), sorted
  std::unordered_map<std::int64_t, std::pair<std::size_t, std::size_t>> cell_range_; // key -> [begin, end) in cells_
};

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/simulation/part_deformation.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Label scheme of simulated scans (\c label of every pixel and of the ground-truth parts):
  * 0 = background, table and planes; object o (0-based), part p (0-based, p < 99): o * 100 + p + 1
  * (o < 1000, so 1 .. 99999); free superquadric s: 100000 + s + 1; box b: 200000 + b + 1
  * (docs/formats/scene_format.md#label-scheme). */
namespace scan_labels
{
constexpr std::uint32_t kBackground = 0;
constexpr std::uint32_t kObjectStride = 100;
constexpr std::uint32_t kMaxObjects = 1000;
constexpr std::uint32_t kSuperquadricBase = 100000;
constexpr std::uint32_t kBoxBase = 200000;
inline std::uint32_t objectPart (std::size_t object, std::size_t part)
{
  return static_cast<std::uint32_t> (object * kObjectStride + part + 1);
}
inline std::uint32_t superquadric (std::size_t index) { return static_cast<std::uint32_t> (kSuperquadricBase + index + 1); }
inline std::uint32_t box (std::size_t index) { return static_cast<std::uint32_t> (kBoxBase + index + 1); }
} // namespace scan_labels

/** \brief One renderable surface of a scene. */
struct ScenePrimitive
{
  enum class Kind
  {
    SUPERQUADRIC,
    BOX,
    PLANE
  };
  Kind kind {Kind::SUPERQUADRIC};
  std::uint32_t label {0};
  /** \brief SUPERQUADRIC: the (deformed) part. */
  DeformedSuperquadric part;
  /** \brief BOX: the box's local-to-world pose. */
  Eigen::Isometry3d box_pose {Eigen::Isometry3d::Identity ()};
  /** \brief BOX: half extents along the box's local axes (scene units). */
  Eigen::Vector3d half_extents {Eigen::Vector3d::Zero ()};
  /** \brief PLANE: a point of the plane (world). */
  Eigen::Vector3d plane_point {Eigen::Vector3d::Zero ()};
  /** \brief PLANE: the unit normal (world). */
  Eigen::Vector3d plane_normal {Eigen::Vector3d::UnitZ ()};
  /** \brief World bounding box (SUPERQUADRIC, BOX). */
  Eigen::AlignedBox3d bounds;

  /** \brief First hit in [t_min, t_max]; a ray starting inside a solid returns t_min. */
  bool intersect (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min, double t_max,
                  double &t) const;
};

/** \brief Ground truth of one placed object. */
struct ObjectGroundTruth
{
  std::string model_name;
  std::string model_file;
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};
  JointAngles joint_angles;
  std::vector<std::string> part_names;
  /** \brief Labels of the parts, index-aligned with the model's parts. */
  std::vector<std::uint32_t> part_labels;
};

/** \brief Output of a simulated scan. */
struct ScanResult
{
  /** \brief Organised width x height cloud in world coordinates (row-major, row 0 at the top of the image), NaN where
    * nothing was hit, is_dense false; sensor_origin_ / sensor_orientation_ hold the sensor pose (camera frame: x right,
    * y down, z along the optical axis). */
  pcl::PointCloud<pcl::PointXYZL> cloud;
  /** \brief Ground-truth parts (objects' parts, then free superquadrics, then boxes): the underlying (size/shape
    * jittered) superquadric, label, support = number of pixels of the part, type SUPERQUADRIC. Boxes are listed as
    * superquadrics with e1 = e2 = 0.1 and a = half extents (an approximation of the box). */
  std::vector<SuperquadricPart> parts;
  /** \brief Deformation of each ground-truth part (index-aligned with \c parts; identity for boxes). */
  std::vector<PartDeformation> deformations;
  /** \brief Per-object ground truth. */
  std::vector<ObjectGroundTruth> objects;
  /** \brief Pixels hit on the planes (label 0). */
  std::size_t plane_pixels {0};
  /** \brief Pixels dropped by projector shadows. */
  std::size_t shadowed_pixels {0};
  /** \brief KINECT sensor: pixels dropped next to depth jumps. */
  std::size_t edge_pixels {0};
  /** \brief KINECT sensor: pixels dropped for a depth outside [min_depth, max_depth]. */
  std::size_t out_of_range_pixels {0};
};

/** \brief Simulated structured-light range scanner: one ray per pixel, nearest hit among all parts
  * (object parts from forwardKinematics() with the scene's deformations, free superquadrics, boxes, planes),
  * Gaussian range noise along the ray and optional projector shadows. With a KINECT sensor
  * (KinectDepthModel) the depth gets depth-dependent noise and disparity quantisation, and pixels at depth
  * jumps or out of the depth range are dropped. Rows run in parallel with OpenMP; the output does not depend
  * on the thread count (per-pixel random numbers are seeded from (seed, pixel)).
  */
class RangeScanner
{
public:
  /** \brief Build the primitives of a scene (forward kinematics, deformations). Never throws.
    * \return false with \a error when the scene cannot be rendered */
  bool setScene (const SceneDescription &scene, std::string &error);

  /** \brief Render the scene set with setScene().
    * \param[out] result the scan and its ground truth
    * \param[out] error the reason when false is returned
    * \param[in] threads OpenMP threads, 0 (the default) = the OpenMP default; the output does not depend on it
    * \return false when no scene is set or the scan fails */
  bool scan (ScanResult &result, std::string &error, int threads = 0) const;

  /** \brief The primitives of the current scene. */
  const std::vector<ScenePrimitive> &primitives () const { return primitives_; }

  /** \brief Nearest hit among all primitives in [t_min, t_max] along origin + t direction.
    * \param[out] t the ray parameter of the hit
    * \param[out] label the label of the hit
    * \return true on a hit */
  bool castRay (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min, double t_max,
                double &t, std::uint32_t &label) const;

  /** \brief True when any primitive is hit in [t_min, t_max] (shadow test). */
  bool occluded (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min,
                 double t_max) const;

  /** \brief Unit ray direction (world) through the centre of pixel (u, v). */
  Eigen::Vector3d pixelDirection (int u, int v) const;

  /** \brief Camera-to-world rotation (columns: x right, y down, z forward). */
  const Eigen::Matrix3d &cameraRotation () const { return camera_rotation_; }

private:
  SceneDescription scene_;
  std::vector<ScenePrimitive> primitives_;
  std::vector<SuperquadricPart> gt_parts_;
  std::vector<PartDeformation> gt_deformations_;
  std::vector<ObjectGroundTruth> gt_objects_;
  Eigen::Matrix3d camera_rotation_ {Eigen::Matrix3d::Identity ()};
  double focal_ {1.0};
  bool ready_ {false};
};

/** \brief Load nothing, render \a scene: setScene() + scan(). */
bool
renderScene (const SceneDescription &scene, ScanResult &result, std::string &error, int threads = 0);

/** \brief The JSON ground-truth sidecar: units, sensor, label scheme, objects (model, pose, joint angles, part
  * labels and supports), free superquadrics and boxes with their labels, supports and deformations. */
std::string
groundTruthToJson (const SceneDescription &scene, const ScanResult &result);

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/object_model.h>
#include <pcl/superquadric/part_deformation.h>
#include <pcl/superquadric/superquadric.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief An articulated object of a scene: a part-level model placed with a pose and joint angles. */
struct SceneObject
{
  /** The model file as written in the scene (relative to the scene file). */
  std::string model_file;
  /** The resolved path of the model file. */
  std::string model_path;
  ObjectModel model;
  /** Local-to-world pose of the model's central part. */
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};
  /** Flexible-joint ZYZ angles, radians, by child part name. */
  JointAngles joint_angles;
};

/** \brief A solid box: half extents along its local axes and a local-to-world pose. */
struct SceneBox
{
  Eigen::Vector3d half_extents {Eigen::Vector3d::Ones ()};
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};
};

/** \brief An infinite plane (e.g. the table). */
struct ScenePlane
{
  Eigen::Vector3d point {Eigen::Vector3d::Zero ()};
  /** Unit normal. */
  Eigen::Vector3d normal {Eigen::Vector3d::UnitZ ()};
};

/** \brief A perspective range sensor. Defaults: 450 x 450 pixels about 58 cm from the centre of a
  * 25 x 25 x 20 cm work space on a table at z = 0 (x, y in [-125, 125] mm, z in [0, 200] mm), seen obliquely
  * from -y (58 degrees below the horizon), with the field of view chosen so that the work space fills the image:
  * its 25 x 25 cm floor spans about 75 % of the image width; only the near top corners of the 20 cm high box
  * fall outside.
  */
struct SensorDescription
{
  int width {450};
  int height {450};
  Eigen::Vector3d position {0.0, -300.0, 550.0};
  Eigen::Vector3d look_at {0.0, 0.0, 50.0};
  Eigen::Vector3d up {0.0, 0.0, 1.0};
  /** Full field of view across the image width, degrees (square pixels). */
  double fov_deg {30.0};
  /** Hits farther than this (along the ray) are dropped. */
  double max_range {2000.0};
};

/** \brief A scene file (format "pcl_superquadric.scene", version 1, see docs/scene_format.md). */
struct SceneDescription
{
  std::string units {"mm"};
  std::vector<SceneObject> objects;
  /** Free superquadrics (ideal; the realism levels perturb them at render time). */
  std::vector<Superquadric> superquadrics;
  std::vector<SceneBox> boxes;
  std::vector<ScenePlane> planes;
  SensorDescription sensor;
  /** Standard deviation of the Gaussian range noise along each ray, scene units. */
  double range_sigma {0.0};
  /** Projector shadows: enabled when the scene has "shadows". */
  bool shadows {false};
  /** Projector position relative to the sensor position (world axes). */
  Eigen::Vector3d projector_offset {Eigen::Vector3d::Zero ()};
  /** "ideal", "realistic" or "custom". */
  std::string realism_name {"ideal"};
  DeformationLevels realism;
  std::uint64_t seed {1};
};

/** \brief Parse and validate a JSON scene. Model paths are resolved relative to \a base_dir and loaded.
  * Never throws; on failure returns false and sets \a error to the key path and the reason, e.g.
  * "objects[1].model: cannot load 'x.json': ...". Unknown keys are rejected.
  */
bool
parseSceneDescription (const std::string &json_text, const std::string &base_dir, SceneDescription &scene,
                       std::string &error);

/** \brief Load and validate a JSON scene file (see parseSceneDescription()); model paths are relative to the
  * scene file's directory. */
bool
loadSceneDescription (const std::string &path, SceneDescription &scene, std::string &error);

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/simulation/part_deformation.h>
#include <pcl/superquadric/common/superquadric.h>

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
  /** \brief The model file as written in the scene (relative to the scene file). */
  std::string model_file;
  /** \brief The resolved path of the model file. */
  std::string model_path;
  /** \brief The loaded model. */
  ObjectModel model;
  /** \brief Local-to-world pose of the model's central part. */
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};
  /** \brief Flexible-joint ZYZ angles, radians, by child part name. */
  JointAngles joint_angles;
};

/** \brief A solid box: half extents along its local axes and a local-to-world pose. */
struct SceneBox
{
  /** \brief Half extents along the box's local axes (scene units, > 0). */
  Eigen::Vector3d half_extents {Eigen::Vector3d::Ones ()};
  /** \brief Local-to-world pose. */
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};
};

/** \brief An infinite plane (e.g. the table). */
struct ScenePlane
{
  /** \brief A point of the plane (world, scene units). */
  Eigen::Vector3d point {Eigen::Vector3d::Zero ()};
  /** \brief Unit normal. */
  Eigen::Vector3d normal {Eigen::Vector3d::UnitZ ()};
};

/** \brief Depth model of a Kinect-class (structured-light triangulation, 640 x 480) sensor, used when
  * SensorDescription::model is KINECT (docs/formats/scene_format.md#kinect-like-sensor-sensor-model-kinect). Lengths
  * in scene units (the defaults below are metres and are scaled by the parser for "mm" or "cm" scenes). Depth z is
  * measured along the optical axis, not along the ray.
  *
  * Per pixel: the true depth z gets Gaussian noise of standard deviation sigma_z = sigma_coefficient * z^2 (the
  * random error grows quadratically with depth: Khoshelham & Oude Elberink, Sensors 12:1437, 2012; the default
  * gives 1.4 mm at 1 m, 3.6 cm at 5 m), then the disparity d = focal_px * baseline / z is quantised to multiples of
  * disparity_step_px, so depth comes in steps of dz = z^2 * disparity_step_px / (focal_px * baseline) (2.9 mm at
  * 1 m, 11.5 mm at 2 m). Pixels within edge_width_px (Chebyshev distance) of a depth jump (neighbour without a hit,
  * or depth differing by more than edge_jump * the smaller depth) lose their depth, as do depths outside
  * [min_depth, max_depth]; the IR projector, baseline to the camera's right, casts shadows.
  */
struct KinectDepthModel
{
  /** \brief Focal length of the disparity image in pixels (at the native 640-pixel width). Default 580. */
  double focal_px {580.0};
  /** \brief Camera-projector baseline. Default 0.075 m. */
  double baseline {0.075};
  /** \brief Disparity quantisation step, pixels. Default 0.125; 0 = no quantisation. */
  double disparity_step_px {0.125};
  /** \brief sigma_z = sigma_coefficient * z^2 (units: 1 / scene unit). Default 1.425e-3 / m. */
  double sigma_coefficient {1.425e-3};
  /** \brief Smallest valid depth. Default 0.5 m. */
  double min_depth {0.5};
  /** \brief Largest valid depth. Default 4.0 m. */
  double max_depth {4.0};
  /** \brief Relative depth jump between neighbouring pixels that makes an edge (fraction of the smaller depth), at
    * the native resolution; an image with a smaller focal length than focal_px scales it by focal_px / focal.
    * Default 0.02. */
  double edge_jump {0.02};
  /** \brief Pixels within this Chebyshev distance of an edge are dropped. Default 1; range [0, 16], 0 = none. */
  int edge_width_px {1};
  /** \brief Projector shadows with the projector at sensor position + baseline * camera x axis (unless the scene
    * gives "shadows" explicitly). Default true. */
  bool projector_shadows {true};
};

/** \brief Sensor models of the simulator. */
enum class SensorModel
{
  /** \brief The default: a structured-light scanner with range noise along the ray (noise.range_sigma), as in the
    * paper's experiments. */
  STRUCTURED_LIGHT,
  /** \brief Kinect-class: 640 x 480, metres, depth-dependent quantised depth, missing depth at edges. */
  KINECT
};

/** \brief A perspective range sensor. Defaults: 450 x 450 pixels about 58 cm from the centre of a
  * 25 x 25 x 20 cm work space on a table at z = 0 (x, y in [-125, 125] mm, z in [0, 200] mm), seen obliquely
  * from -y (58 degrees below the horizon), with the field of view chosen so that the work space fills the image:
  * its 25 x 25 cm floor spans about 75 % of the image width; only the near top corners of the 20 cm high box
  * fall outside.
  */
struct SensorDescription
{
  /** \brief Image width, pixels. Default 450. */
  int width {450};
  /** \brief Image height, pixels. Default 450. */
  int height {450};
  /** \brief The sensor's position (world, scene units). Default (0, -300, 550) mm. */
  Eigen::Vector3d position {0.0, -300.0, 550.0};
  /** \brief The point the optical axis passes through (world, scene units). Default (0, 0, 50) mm. */
  Eigen::Vector3d look_at {0.0, 0.0, 50.0};
  /** \brief The world direction that is up in the image. Default +z. */
  Eigen::Vector3d up {0.0, 0.0, 1.0};
  /** \brief Full field of view across the image width, degrees (square pixels). Default 30. */
  double fov_deg {30.0};
  /** \brief Hits farther than this (along the ray, scene units) are dropped. Default 2000 mm. */
  double max_range {2000.0};
  /** \brief STRUCTURED_LIGHT (default) or KINECT ("sensor": {"model": "kinect"}: defaults 640 x 480, fov 57.8
    * degrees (focal 580 px), max_range 10 m, about 1.2 m above and in front of the origin). */
  SensorModel model {SensorModel::STRUCTURED_LIGHT};
  /** \brief Depth model used when model is KINECT. */
  KinectDepthModel kinect;
};

/** \brief A scene file (format "pcl_superquadric.scene", version 1, see docs/formats/scene_format.md). */
struct SceneDescription
{
  /** \brief Length unit of the scene and its models: "mm" (default), "cm" or "m". */
  std::string units {"mm"};
  /** \brief Placed object models. */
  std::vector<SceneObject> objects;
  /** \brief Free superquadrics (ideal; the realism levels perturb them at render time). */
  std::vector<Superquadric> superquadrics;
  /** \brief Solid boxes. */
  std::vector<SceneBox> boxes;
  /** \brief Infinite planes (two-sided). */
  std::vector<ScenePlane> planes;
  /** \brief The sensor. */
  SensorDescription sensor;
  /** \brief Standard deviation of the Gaussian range noise along each ray, scene units. Default 0; >= 0. */
  double range_sigma {0.0};
  /** \brief Projector shadows: enabled when the scene has "shadows". Default false. */
  bool shadows {false};
  /** \brief Projector position relative to the sensor position (world axes, scene units). */
  Eigen::Vector3d projector_offset {Eigen::Vector3d::Zero ()};
  /** \brief "ideal" (default), "realistic" or "custom". */
  std::string realism_name {"ideal"};
  /** \brief The part deformations of the realism level. */
  DeformationLevels realism;
  /** \brief Seeds the noise and the deformations. Default 1. */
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

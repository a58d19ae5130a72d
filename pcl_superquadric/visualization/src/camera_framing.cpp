/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Framing of SceneRenderer: the camera that frames the scene from the sensor, and the projection to pixels.
 */
#include "scene_renderer_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace detail
{
/** Camera basis: unit viewing direction d, unit up u (orthogonal to d), right r = d x u (VTK's screen x). */
bool
cameraBasis (const Camera &camera, Eigen::Vector3d &d, Eigen::Vector3d &u, Eigen::Vector3d &r)
{
  d = camera.focal_point - camera.position;
  if (!(d.norm () > 0.0) || !d.allFinite ())
    return false;
  d.normalize ();
  u = camera.view_up - camera.view_up.dot (d) * d;
  if (!(u.norm () > 1e-12))
    return false;
  u.normalize ();
  r = d.cross (u);
  return true;
}
} // namespace detail

using detail::cameraBasis;
using detail::kPi;
using detail::planeCorners;
using detail::tessellate;

template <typename Visitor>
void
SceneRenderer::forEachScenePoint (Visitor &&visit) const
{
  for (const Eigen::Vector3f &p : points_)
    visit (p.cast<double> ());
  std::vector<Eigen::Vector3d> vertices;
  for (const SuperquadricPart &part : parts_)
  {
    if (part.type == PartModelType::PLANE)
    {
      for (const Eigen::Vector3d &corner : planeCorners (part.model))
        visit (corner);
      continue;
    }
    // A coarser grid than the rendered mesh is plenty for framing; it keeps the extreme points (poles and
    // omega = 0, +-pi/2, -pi on the equator) on the grid.
    tessellate (part.model, 16, 32, vertices, nullptr);
    for (const Eigen::Vector3d &v : vertices)
      if (v.allFinite ())
        visit (v);
  }
}

Camera
SceneRenderer::getCamera () const
{
  if (options_.camera)
    return *options_.camera;

  Camera camera;
  camera.view_angle = options_.view_angle;

  // Bounding box of everything and the centroid of the cloud (of the part centres without a cloud).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant (std::numeric_limits<double>::infinity ());
  Eigen::Vector3d hi = -lo;
  std::size_t count = 0;
  forEachScenePoint ([&] (const Eigen::Vector3d &p) {
    lo = lo.cwiseMin (p);
    hi = hi.cwiseMax (p);
    ++count;
  });
  const Eigen::Matrix3d &orientation = options_.sensor_orientation;
  const Eigen::Vector3d optical_axis = orientation.col (2).normalized ();
  if (count == 0)
  {
    camera.position = options_.sensor_origin;
    camera.focal_point = options_.sensor_origin + optical_axis;
    camera.view_up = -orientation.col (1);
    return camera;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  if (!points_.empty ())
  {
    for (const Eigen::Vector3f &p : points_)
      centroid += p.cast<double> ();
    centroid /= static_cast<double> (points_.size ());
  }
  else
  {
    for (const SuperquadricPart &part : parts_)
      centroid += part.model.getTranslation ();
    centroid /= static_cast<double> (parts_.size ());
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double diagonal = (hi - lo).norm ();

  Eigen::Vector3d d = centroid - options_.sensor_origin;
  if (!(d.norm () > 1e-9 * (1.0 + diagonal + centroid.norm ())) || !d.allFinite ())
    d = optical_axis;
  d.normalize ();
  Eigen::Vector3d up = -orientation.col (1);
  up -= up.dot (d) * d;
  if (!(up.norm () > 1e-6))
  {
    // Looking along the sensor's y axis: use its z axis as the image's up direction.
    up = orientation.col (2) - orientation.col (2).dot (d) * d;
    if (!(up.norm () > 1e-6))
      up = d.unitOrthogonal ();
  }
  up.normalize ();
  const Eigen::Vector3d right = d.cross (up);

  // Distance D from the box centre such that every point p (relative coordinates x right, y up, z along d)
  // satisfies |x| <= tan_h (D + z) and |y| <= tan_v (D + z), with a 5% margin on each side.
  const double half_angle = 0.5 * std::clamp (camera.view_angle, 1.0, 170.0) * kPi / 180.0;
  const double tan_v = std::tan (half_angle) / 1.05;
  const double aspect = static_cast<double> (std::max (options_.width, 1)) / std::max (options_.height, 1);
  const double tan_h = std::tan (half_angle) * aspect / 1.05;
  double distance = 0.0;
  forEachScenePoint ([&] (const Eigen::Vector3d &p) {
    const Eigen::Vector3d q = p - centre;
    const double x = std::abs (q.dot (right));
    const double y = std::abs (q.dot (up));
    const double z = q.dot (d);
    distance = std::max (distance, std::max (x / tan_h, y / tan_v) - z);
  });
  distance = std::max (distance, diagonal > 0.0 ? 0.01 * diagonal : 1.0);
  camera.focal_point = centre;
  camera.position = centre - distance * d;
  camera.view_up = up;
  return camera;
}

bool
SceneRenderer::projectToPixel (const Eigen::Vector3d &world, Eigen::Vector2d &pixel) const
{
  return projectToPixel (getCamera (), options_.width, options_.height, world, pixel);
}

bool
SceneRenderer::projectToPixel (const Camera &camera, int width, int height, const Eigen::Vector3d &world,
                               Eigen::Vector2d &pixel)
{
  Eigen::Vector3d d, u, r;
  if (!cameraBasis (camera, d, u, r) || !(camera.view_angle > 0.0 && camera.view_angle < 180.0))
    return false;
  const Eigen::Vector3d q = world - camera.position;
  const double z = q.dot (d);
  if (!(z > 0.0))
    return false;
  // vtkCamera: the view angle is vertical, the image centre is on the optical axis.
  const double f = 0.5 * height / std::tan (0.5 * camera.view_angle * kPi / 180.0);
  pixel.x () = 0.5 * width + f * q.dot (r) / z;
  pixel.y () = 0.5 * height - f * q.dot (u) / z;
  return true;
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl

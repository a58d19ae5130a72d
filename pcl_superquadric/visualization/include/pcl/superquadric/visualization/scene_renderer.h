/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/visualization/palette.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
/** \brief A perspective camera (same conventions as vtkCamera). */
struct Camera
{
  /** \brief Eye position in world coordinates. */
  Eigen::Vector3d position {0.0, 0.0, 0.0};
  /** \brief Point looked at, in world coordinates. */
  Eigen::Vector3d focal_point {0.0, 0.0, 1.0};
  /** \brief Direction that appears upwards in the image. */
  Eigen::Vector3d view_up {0.0, -1.0, 0.0};
  /** \brief Vertical field of view in degrees. */
  double view_angle {30.0};
};

/** \brief How cloud points are coloured. */
enum class PointColoring
{
  /** \brief By the \c label field when the cloud has one, else by the \c rgb / \c rgba field when it has one, else by
    * depth. */
  AUTO,
  /** \brief By the distance from RenderOptions::sensor_origin, through depthColor(). */
  DEPTH,
  /** \brief All points RenderOptions::point_color. */
  SINGLE
};

/** \brief Rendering parameters of a SceneRenderer.
  *
  * Default camera (when \a camera is not set): a sensor-like view "from the camera's side" of a range image.
  * The viewing direction is from \a sensor_origin towards the centroid of the cloud (of the parts when there
  * is no cloud); when the two coincide it is the sensor's optical axis, \a sensor_orientation * (0, 0, 1),
  * i.e. +z for the identity. Image up is \a sensor_orientation * (0, -1, 0) made orthogonal to the viewing
  * direction, so with the identity orientation the view is the usual range-scanner / PCL convention: looking
  * along +z, x to the right, y downwards in the image. The eye is then moved along the viewing direction so
  * that every point and every part fits the image with a small margin, and looks at the centre of the
  * bounding box of the scene.
  */
struct RenderOptions
{
  /** \brief Image width in pixels. Default 1024; > 0. */
  int width {1024};
  /** \brief Image height in pixels. Default 768; > 0. */
  int height {768};
  /** \brief Background colour, RGB in [0, 1]. Default white. */
  Eigen::Vector3d background {1.0, 1.0, 1.0};
  /** \brief Rendered size of cloud points in pixels. Default 2. */
  double point_size {2.0};
  /** \brief Opacity of superquadric and plane surfaces, in [0, 1]. Default 0.45. */
  double surface_opacity {0.45};
  /** \brief Latitude (eta) subdivisions of the superquadric surface mesh. Default 48. */
  int surface_resolution_eta {48};
  /** \brief Longitude (omega) subdivisions of the superquadric surface mesh. Default 96. */
  int surface_resolution_omega {96};
  /** \brief Point colouring mode, applied when a cloud is added. Default AUTO. */
  PointColoring point_coloring {PointColoring::AUTO};
  /** \brief Point colour for PointColoring::SINGLE, RGB in [0, 1]. */
  Eigen::Vector3d point_color {0.15, 0.35, 0.75};
  /** \brief Sensor position (as in a PCD header's VIEWPOINT): origin of the default view and of depth. */
  Eigen::Vector3d sensor_origin {Eigen::Vector3d::Zero ()};
  /** \brief Sensor orientation (as in a PCD header's VIEWPOINT), used for the default view's up direction. */
  Eigen::Matrix3d sensor_orientation {Eigen::Matrix3d::Identity ()};
  /** \brief Vertical field of view of the default camera, in degrees. Default 30. */
  double view_angle {30.0};
  /** \brief Explicit camera; when unset the default sensor-like camera described above is used. */
  std::optional<Camera> camera;
};

/** \brief A rendered RGB image, rows from the top, 3 bytes per pixel. */
struct Image
{
  /** \brief Width in pixels. */
  int width {0};
  /** \brief Height in pixels. */
  int height {0};
  /** \brief width x height x 3 bytes, R G B per pixel, rows from the top. */
  std::vector<std::uint8_t> rgb;

  /** \brief Colour of pixel (\a col, \a row), row 0 at the top. */
  Color8
  at (int col, int row) const
  {
    const std::size_t i = 3 * (static_cast<std::size_t> (row) * static_cast<std::size_t> (width) +
                               static_cast<std::size_t> (col));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/** \brief Offscreen renderer of a segmented point cloud together with its part-level description:
  * opaque cloud points coloured by label (or depth), superquadrics as translucent tessellated surfaces and
  * plane parts as translucent rectangles with an outline, both in the colour of their label.
  *
  * Pure VTK (no PCLVisualizer, no interactor); the VTK pipeline is only built inside renderToImage() /
  * renderToPNG(), on an X connection the library has opened and checked itself (VTK 9.1 would abort the
  * process on display or GLX failures), so a missing or failing display is reported as an error and never
  * crashes the process. Adding data and computing the camera need no display.
  *
  * \code
  * SceneRenderer renderer;
  * renderer.addCloud (cloud);    // pcl::PCLPointCloud2 or pcl::PointCloud<PointT> with x y z [label]
  * renderer.addParts (parts);    // e.g. from loadSuperquadricPCD ()
  * std::string error;
  * if (!renderer.renderToPNG ("scene.png", error))
  *   PCL_ERROR ("%s\n", error.c_str ());
  * \endcode
  */
class SceneRenderer
{
public:
  /** \brief Renderer with the given options. \param[in] options rendering parameters */
  explicit SceneRenderer (const RenderOptions &options = RenderOptions ());

  /** \brief Replace the options. Point colours of clouds added earlier are kept. */
  void
  setOptions (const RenderOptions &options) { options_ = options; }
  /** \brief The current options. */
  const RenderOptions &
  getOptions () const { return options_; }

  /** \brief Add the points of a cloud with any fields. Requires x, y and z (FLOAT32 or FLOAT64); non-finite
    * points are skipped. Colours are computed now, from the options' point_coloring: a \c label field
    * (any integer or float type) gives labelColor(); \c rgb / \c rgba the stored colour; depth is the distance
    * from the options' sensor_origin, normalised over this cloud.
    * \param[in] cloud the cloud
    * \param[out] error the reason when false is returned (may be null)
    * \return false when the cloud lacks x, y or z or its data is inconsistent with its header
    */
  bool
  addCloud (const pcl::PCLPointCloud2 &cloud, std::string *error = nullptr);

  /** \brief Add the points of a typed cloud (converted with pcl::toPCLPointCloud2, so a \c label field of
    * e.g. pcl::PointXYZL is used for colouring).
    * \param[in] cloud the cloud
    * \param[out] error the reason when false is returned (may be null)
    */
  template <typename PointT>
  bool
  addCloud (const pcl::PointCloud<PointT> &cloud, std::string *error = nullptr)
  {
    pcl::PCLPointCloud2 blob;
    pcl::toPCLPointCloud2 (cloud, blob);
    return addCloud (blob, error);
  }

  /** \brief Add parts: superquadrics are drawn as translucent surfaces tessellated on an (eta, omega) grid of
    * the parametric surface, planes as translucent rectangles (centre x y z, half extents a1, a2 along the
    * rotation's local x and y). Each part is coloured with labelColor() of its label.
    * \param[in] parts the parts; invalid superquadrics (Superquadric::isValid() false) are skipped
    */
  void
  addParts (const std::vector<SuperquadricPart> &parts);

  /** \brief Remove all points and parts. */
  void
  clear ();

  /** \brief Number of points added so far. */
  std::size_t
  getPointCount () const { return points_.size (); }
  /** \brief Number of parts added so far. */
  std::size_t
  getPartCount () const { return parts_.size (); }

  /** \brief The camera renderToImage() uses: the options' camera if set, otherwise the default sensor-like
    * camera fitted to the current content (see RenderOptions). Needs no display.
    */
  Camera
  getCamera () const;

  /** \brief Project a world point into the image with getCamera().
    * \param[in] world the point
    * \param[out] pixel (column, row) in pixels, row 0 at the top of the image
    * \return false when the point is behind the camera
    */
  bool
  projectToPixel (const Eigen::Vector3d &world, Eigen::Vector2d &pixel) const;

  /** \brief Project a world point with a given camera (no scene needed; cheaper for many points, since
    * getCamera () visits the whole scene).
    * \param[in] camera the camera, e.g. from getCamera ()
    * \param[in] width image width in pixels
    * \param[in] height image height in pixels
    * \param[in] world the point
    * \param[out] pixel (column, row) in pixels, row 0 at the top of the image
    * \return false when the point is behind the camera or the camera is degenerate
    */
  static bool
  projectToPixel (const Camera &camera, int width, int height, const Eigen::Vector3d &world,
                  Eigen::Vector2d &pixel);

  /** \brief Render the scene offscreen.
    *
    * Never terminates the process: a missing or unusable X display, missing GLX / OpenGL, X protocol errors and
    * the X server going away are all reported through \a error. When the calling process is single-threaded
    * (the usual case for tools; the GL driver's threads end with each render) the rendering runs in a forked
    * child process, so that even a crash inside the GL driver (Mesa can crash when the X server dies during its
    * GLX set-up) becomes an error; with other threads running it stays in this process, where such driver
    * crashes cannot be caught. Transient connection refusals (an X server without -noreset, e.g. xvfb-run's,
    * resets when its last client disconnects) are retried for a few seconds. See
    * docs/development.md#rendering-and-the-x-display.
    * \param[out] image the rendered image (options' width x height)
    * \param[out] error the reason when false is returned (e.g. no display, no OpenGL, VTK error)
    * \return true on success
    */
  bool
  renderToImage (Image &image, std::string &error) const;

  /** \brief Render the scene offscreen and write it as a PNG file, atomically (writeFileAtomically()), so
    * that a failure never leaves a partial file or clobbers an existing one.
    * \param[in] path output file name
    * \param[out] error the reason when false is returned
    * \return true on success
    */
  bool
  renderToPNG (const std::string &path, std::string &error) const;

  /** \brief Write an image as a PNG file, atomically. Needs no display.
    * \param[in] path output file name
    * \param[in] image the image
    * \param[out] error the reason when false is returned
    */
  static bool
  writePNG (const std::string &path, const Image &image, std::string &error);

private:
  /** \brief renderToImage () in this process (options already validated). */
  bool
  renderHere (Image &image, std::string &error) const;

  /** \brief Visit the scene geometry (points, part mesh vertices, plane corners) for framing. */
  template <typename Visitor>
  void
  forEachScenePoint (Visitor &&visit) const;

  RenderOptions options_;
  std::vector<Eigen::Vector3f> points_;
  std::vector<Color8> colors_;
  std::vector<SuperquadricPart> parts_;
};

} // namespace visualization
} // namespace superquadric
} // namespace pcl

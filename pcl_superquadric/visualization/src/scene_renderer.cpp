/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/visualization/scene_renderer.h>
#include <pcl/superquadric/io/atomic_file.h>

#include "x_connection.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cerrno>
#include <type_traits>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxImageSize = 16384;

/** Size in bytes of a PCLPointField datatype, 0 when unknown. */
std::size_t
fieldSize (std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
  case pcl::PCLPointField::UINT8:
    return 1;
  case pcl::PCLPointField::INT16:
  case pcl::PCLPointField::UINT16:
    return 2;
  case pcl::PCLPointField::INT32:
  case pcl::PCLPointField::UINT32:
  case pcl::PCLPointField::FLOAT32:
    return 4;
  case pcl::PCLPointField::FLOAT64:
    return 8;
  default:
    return 0;
  }
}

template <typename T>
T
loadUnaligned (const std::uint8_t *p)
{
  T value;
  std::memcpy (&value, p, sizeof (T));
  return value;
}

/** Value of a scalar field as a double. */
double
readScalar (const std::uint8_t *p, std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
    return loadUnaligned<std::int8_t> (p);
  case pcl::PCLPointField::UINT8:
    return loadUnaligned<std::uint8_t> (p);
  case pcl::PCLPointField::INT16:
    return loadUnaligned<std::int16_t> (p);
  case pcl::PCLPointField::UINT16:
    return loadUnaligned<std::uint16_t> (p);
  case pcl::PCLPointField::INT32:
    return loadUnaligned<std::int32_t> (p);
  case pcl::PCLPointField::UINT32:
    return loadUnaligned<std::uint32_t> (p);
  case pcl::PCLPointField::FLOAT32:
    return loadUnaligned<float> (p);
  case pcl::PCLPointField::FLOAT64:
    return loadUnaligned<double> (p);
  default:
    return std::numeric_limits<double>::quiet_NaN ();
  }
}

const pcl::PCLPointField *
findField (const pcl::PCLPointCloud2 &cloud, const std::string &name)
{
  for (const pcl::PCLPointField &field : cloud.fields)
    if (field.name == name)
      return &field;
  return nullptr;
}

/** Label of a label-field value: integral, non-negative, else 0 (unlabelled). */
std::uint32_t
toLabel (double value)
{
  if (!std::isfinite (value) || value < 0.0 || value > 4294967295.0)
    return 0;
  return static_cast<std::uint32_t> (value);
}

void
setError (std::string *error, const std::string &message)
{
  if (error)
    *error = message;
}

/** Vertices (and normals) of the (eta, omega) grid of a superquadric: (n_eta + 1) rows of n_omega. */
void
tessellate (const Superquadric &sq, int n_eta, int n_omega, std::vector<Eigen::Vector3d> &points,
            std::vector<Eigen::Vector3d> *normals)
{
  points.clear ();
  if (normals)
    normals->clear ();
  points.reserve (static_cast<std::size_t> (n_eta + 1) * n_omega);
  for (int i = 0; i <= n_eta; ++i)
  {
    const double eta = -0.5 * kPi + kPi * i / n_eta;
    for (int j = 0; j < n_omega; ++j)
    {
      const double omega = -kPi + 2.0 * kPi * j / n_omega;
      points.push_back (sq.surfacePoint (eta, omega));
      if (normals)
        normals->push_back (sq.surfaceNormal (eta, omega));
    }
  }
}

/** The four corners of a plane patch (centre +- a1 x +- a2 y), counter-clockwise about the normal. */
std::array<Eigen::Vector3d, 4>
planeCorners (const Superquadric &model)
{
  const Eigen::Vector3d c = model.getTranslation ();
  const Eigen::Vector3d x = model.getRotation ().col (0) * model.getSize ()[0];
  const Eigen::Vector3d y = model.getRotation ().col (1) * model.getSize ()[1];
  return {c - x - y, c + x - y, c + x + y, c - x + y};
}

bool
planeIsDrawable (const SuperquadricPart &part)
{
  const Eigen::Vector3d &s = part.model.getSize ();
  return part.model.getTranslation ().allFinite () && part.model.getRotation ().allFinite () &&
         std::isfinite (s[0]) && std::isfinite (s[1]) && (s[0] > 0.0 || s[1] > 0.0);
}

bool
validOptions (const RenderOptions &o, std::string &error)
{
  if (o.width < 1 || o.height < 1 || o.width > kMaxImageSize || o.height > kMaxImageSize)
  {
    error = "image size " + std::to_string (o.width) + "x" + std::to_string (o.height) + " out of range [1, " +
            std::to_string (kMaxImageSize) + "]";
    return false;
  }
  if (!(o.point_size > 0.0) || !std::isfinite (o.point_size))
  {
    error = "point size must be positive";
    return false;
  }
  if (!(o.surface_opacity >= 0.0 && o.surface_opacity <= 1.0))
  {
    error = "surface opacity must be in [0, 1]";
    return false;
  }
  if (o.surface_resolution_eta < 2 || o.surface_resolution_omega < 3)
  {
    error = "surface resolution must be at least 2 (eta) x 3 (omega)";
    return false;
  }
  if (!o.background.allFinite ())
  {
    error = "non-finite background colour";
    return false;
  }
  return true;
}

/** Collects VTK error events of the objects it observes instead of letting VTK print them. Also observes
  * ExitEvent, which vtkXOpenGLRenderWindow invokes instead of calling abort () when it cannot find GLX or create
  * a context (it aborts only when nobody observes ExitEvent). */
class ErrorObserver : public vtkCommand
{
public:
  static ErrorObserver *
  New ()
  {
    return new ErrorObserver;
  }

  void
  Execute (vtkObject *, unsigned long event, void *data) override
  {
    if (event == vtkCommand::ExitEvent)
    {
      has_error = true;
      append ("VTK could not set up an OpenGL window on the X display");
      return;
    }
    if (event != vtkCommand::ErrorEvent)
      return;
    has_error = true;
    if (data)
      append (static_cast<const char *> (data));
  }

  void
  append (const std::string &text)
  {
    if (!message.empty ())
      message += "; ";
    message += text;
  }

  bool has_error {false};
  std::string message;
};

void
toVtkColor (const Color8 &c, double rgb[3])
{
  for (int k = 0; k < 3; ++k)
    rgb[k] = c[k] / 255.0;
}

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
} // namespace

SceneRenderer::SceneRenderer (const RenderOptions &options) : options_ (options) {}

bool
SceneRenderer::addCloud (const pcl::PCLPointCloud2 &cloud, std::string *error)
{
  const pcl::PCLPointField *fx = findField (cloud, "x");
  const pcl::PCLPointField *fy = findField (cloud, "y");
  const pcl::PCLPointField *fz = findField (cloud, "z");
  if (!fx || !fy || !fz)
  {
    setError (error, "the cloud has no x, y and z fields");
    return false;
  }
  const std::size_t width = cloud.width;
  const std::size_t height = cloud.height;
  const std::size_t point_step = cloud.point_step;
  const std::size_t row_step = cloud.row_step != 0 ? cloud.row_step : width * point_step;
  if (width * height == 0)
    return true;
  if (point_step == 0 || row_step < width * point_step || cloud.data.size () < row_step * height)
  {
    setError (error, "the cloud's data size does not match its header (width, height, point_step)");
    return false;
  }
  const auto fits = [point_step] (const pcl::PCLPointField *f) {
    const std::size_t size = fieldSize (f->datatype);
    return size != 0 && f->offset + size <= point_step;
  };
  for (const pcl::PCLPointField *f : {fx, fy, fz})
    if (!fits (f) || (f->datatype != pcl::PCLPointField::FLOAT32 && f->datatype != pcl::PCLPointField::FLOAT64))
    {
      setError (error, "field '" + f->name + "' must be a FLOAT32 or FLOAT64 scalar inside the point");
      return false;
    }

  const pcl::PCLPointField *flabel = findField (cloud, "label");
  if (flabel && !fits (flabel))
    flabel = nullptr;
  const pcl::PCLPointField *frgb = findField (cloud, "rgb");
  if (!frgb)
    frgb = findField (cloud, "rgba");
  if (frgb && (fieldSize (frgb->datatype) != 4 || !fits (frgb)))
    frgb = nullptr;

  enum class Mode { LABEL, RGB, DEPTH, SINGLE } mode = Mode::DEPTH;
  switch (options_.point_coloring)
  {
  case PointColoring::AUTO:
    mode = flabel ? Mode::LABEL : (frgb ? Mode::RGB : Mode::DEPTH);
    break;
  case PointColoring::DEPTH:
    mode = Mode::DEPTH;
    break;
  case PointColoring::SINGLE:
    mode = Mode::SINGLE;
    break;
  }

  const std::size_t first = points_.size ();
  std::vector<double> depth;
  for (std::size_t row = 0; row < height; ++row)
    for (std::size_t col = 0; col < width; ++col)
    {
      const std::uint8_t *p = cloud.data.data () + row * row_step + col * point_step;
      const Eigen::Vector3d xyz (readScalar (p + fx->offset, fx->datatype), readScalar (p + fy->offset, fy->datatype),
                                 readScalar (p + fz->offset, fz->datatype));
      if (!xyz.allFinite ())
        continue;
      points_.push_back (xyz.cast<float> ());
      Color8 c {0, 0, 0};
      switch (mode)
      {
      case Mode::LABEL:
        c = labelColor (toLabel (readScalar (p + flabel->offset, flabel->datatype)));
        break;
      case Mode::RGB: {
        const std::uint32_t v = loadUnaligned<std::uint32_t> (p + frgb->offset);
        c = {static_cast<std::uint8_t> ((v >> 16) & 0xff), static_cast<std::uint8_t> ((v >> 8) & 0xff),
             static_cast<std::uint8_t> (v & 0xff)};
        break;
      }
      case Mode::DEPTH:
        depth.push_back ((xyz - options_.sensor_origin).norm ());
        break;
      case Mode::SINGLE:
        for (int k = 0; k < 3; ++k)
          c[k] = static_cast<std::uint8_t> (std::lround (std::clamp (options_.point_color[k], 0.0, 1.0) * 255.0));
        break;
      }
      colors_.push_back (c);
    }
  if (mode == Mode::DEPTH && !depth.empty ())
  {
    const auto [lo, hi] = std::minmax_element (depth.begin (), depth.end ());
    const double range = *hi - *lo;
    for (std::size_t i = 0; i < depth.size (); ++i)
      colors_[first + i] = depthColor (range > 0.0 ? (depth[i] - *lo) / range : 0.5);
  }
  return true;
}

void
SceneRenderer::addParts (const std::vector<SuperquadricPart> &parts)
{
  for (const SuperquadricPart &part : parts)
  {
    if (part.type == PartModelType::PLANE ? planeIsDrawable (part) : part.model.isValid ())
      parts_.push_back (part);
  }
}

void
SceneRenderer::clear ()
{
  points_.clear ();
  colors_.clear ();
  parts_.clear ();
}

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

namespace
{
/** Number of threads of this process, 0 when unknown. */
int
threadCount ()
{
  std::FILE *status = std::fopen ("/proc/self/status", "r");
  if (status == nullptr)
    return 0;
  int threads = 0;
  char line[256];
  while (std::fgets (line, sizeof (line), status) != nullptr)
    if (std::strncmp (line, "Threads:", 8) == 0)
    {
      threads = std::atoi (line + 8);
      break;
    }
  std::fclose (status);
  return threads;
}

/** Moves all \a size bytes through \a io (::read or ::write), retrying after signals; false on EOF or error. */
template <typename Buffer, typename Io>
bool
transferAll (int fd, Buffer *data, std::size_t size, Io io)
{
  auto *p = reinterpret_cast<std::conditional_t<std::is_const_v<Buffer>, const char, char> *> (data);
  while (size > 0)
  {
    const ssize_t n = io (fd, p, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    p += n;
    size -= static_cast<std::size_t> (n);
  }
  return true;
}

bool
writeAll (int fd, const void *data, std::size_t size)
{
  return transferAll (fd, data, size, ::write);
}

bool
readAll (int fd, void *data, std::size_t size)
{
  return transferAll (fd, data, size, ::read);
}

/** What the rendering child process sends back, followed by the error text and the pixels. */
struct ChildResult
{
  std::uint32_t magic {0x51534952}; // "RISQ"
  std::uint32_t ok {0};
  std::int32_t width {0};
  std::int32_t height {0};
  std::uint64_t error_size {0};
  std::uint64_t rgb_size {0};
};
constexpr std::uint64_t kMaxErrorSize = 1 << 20;
} // namespace

bool
SceneRenderer::renderToImage (Image &image, std::string &error) const
{
  error.clear ();
  if (!validOptions (options_, error))
    return false;
  const char *display = std::getenv ("DISPLAY");
  if (display == nullptr || *display == '\0')
  {
    error = "cannot render: no X display usable for OpenGL (the DISPLAY environment variable is not set); VTK "
            "needs one, run under a virtual X server, e.g. `xvfb-run -a <program> ...`";
    return false;
  }
  // Rendering runs in a child process when this one is single-threaded (fork () is safe then; the GL driver's
  // threads end with each render, so this is the usual case): whatever happens inside Xlib, Mesa or VTK, even a
  // crash when the X server dies during GLX set-up, then becomes an error here. With other threads running, a
  // fork () could inherit a lock held by one of them, so rendering stays in this process (hardened as well, see
  // detail::XConnection, but not against crashes inside the GL driver).
  if (threadCount () == 1)
  {
    int fds[2];
    if (::pipe2 (fds, O_CLOEXEC) == 0)
    {
      std::fflush (nullptr); // or the child could write out this process's buffered output again
      const pid_t pid = ::fork ();
      if (pid == 0)
      {
        ::close (fds[0]);
        std::signal (SIGPIPE, SIG_IGN);
        // A crash here is reported by the parent: no crash handler of the application in this copy of it.
        for (const int crash : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
          std::signal (crash, SIG_DFL);
        Image child_image;
        std::string child_error;
        bool ok = false;
        try
        {
          ok = renderHere (child_image, child_error);
        }
        catch (const std::exception &e)
        {
          child_error = std::string ("rendering failed: ") + e.what ();
        }
        catch (...)
        {
          child_error = "rendering failed: unknown exception";
        }
        ChildResult result;
        result.ok = ok ? 1 : 0;
        result.width = ok ? child_image.width : 0;
        result.height = ok ? child_image.height : 0;
        result.error_size = std::min<std::uint64_t> (child_error.size (), kMaxErrorSize);
        result.rgb_size = ok ? child_image.rgb.size () : 0;
        const bool sent = writeAll (fds[1], &result, sizeof (result)) &&
                          writeAll (fds[1], child_error.data (), result.error_size) &&
                          writeAll (fds[1], child_image.rgb.data (), result.rgb_size);
        ::_exit (sent ? 0 : 1); // no atexit handlers, no static destructors of the parent's objects
      }
      if (pid > 0)
      {
        ::close (fds[1]);
        ChildResult result;
        std::string child_error;
        Image child_image;
        bool complete = readAll (fds[0], &result, sizeof (result)) && result.magic == ChildResult ().magic &&
                        result.error_size <= kMaxErrorSize;
        if (complete)
        {
          child_error.resize (result.error_size);
          complete = readAll (fds[0], &child_error[0], child_error.size ());
        }
        if (complete && result.ok)
        {
          complete = result.width == options_.width && result.height == options_.height &&
                     result.rgb_size == 3ull * static_cast<std::uint64_t> (result.width) * result.height;
          if (complete)
          {
            child_image.width = result.width;
            child_image.height = result.height;
            child_image.rgb.resize (result.rgb_size);
            complete = readAll (fds[0], child_image.rgb.data (), child_image.rgb.size ());
          }
        }
        ::close (fds[0]);
        int status = 0;
        pid_t waited = -1;
        do
          waited = ::waitpid (pid, &status, 0);
        while (waited < 0 && errno == EINTR);
        if (complete)
        {
          if (!result.ok)
          {
            error = child_error.empty () ? std::string ("rendering failed") : child_error;
            return false;
          }
          image = std::move (child_image);
          return true;
        }
        if (waited == pid && WIFSIGNALED (status))
          error = "rendering failed: the rendering process was killed by signal " +
                  std::to_string (WTERMSIG (status)) + " (" + strsignal (WTERMSIG (status)) +
                  ") inside VTK / OpenGL, e.g. because the X display went away";
        else if (waited == pid && WIFEXITED (status))
          error = "rendering failed: the rendering process exited with status " +
                  std::to_string (WEXITSTATUS (status)) +
                  " without a result (Xlib exits so when the X server goes away while connecting)";
        else
          error = "rendering failed: the rendering process ended without a result";
        return false;
      }
      // fork () failed: render here.
      ::close (fds[0]);
      ::close (fds[1]);
    }
  }
  return renderHere (image, error);
}

bool
SceneRenderer::renderHere (Image &image, std::string &error) const
{
  // Our own checked connection, handed to VTK (see detail::XConnection for why VTK must not open one): it
  // outlives every VTK object below, which are destroyed in reverse order of declaration.
  std::string why;
  const std::unique_ptr<detail::XConnection> x = detail::XConnection::open (why);
  if (!x)
  {
    error = "cannot render: no X display usable for OpenGL (" + why +
            "); VTK needs one, run under a virtual X server, e.g. `xvfb-run -a <program> ...`";
    return false;
  }
  const auto x_failure = [&x] (const std::string &what) {
    return what + ": " + x->errors ();
  };

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground (options_.background.x (), options_.background.y (), options_.background.z ());

  // Cloud points: opaque, unlit, colour per point.
  if (!points_.empty ())
  {
    const vtkIdType n = static_cast<vtkIdType> (points_.size ());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat ();
    points->SetNumberOfPoints (n);
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName ("colors");
    colors->SetNumberOfComponents (3);
    colors->SetNumberOfTuples (n);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues (n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      const Eigen::Vector3f &p = points_[static_cast<std::size_t> (i)];
      points->SetPoint (i, p.x (), p.y (), p.z ());
      const Color8 &c = colors_[static_cast<std::size_t> (i)];
      colors->SetTypedTuple (i, c.data ());
      connectivity->SetValue (i, i);
    }
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues (n + 1);
    for (vtkIdType i = 0; i <= n; ++i)
      offsets->SetValue (i, i);
    vtkNew<vtkCellArray> vertices;
    vertices->SetData (offsets, connectivity);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints (points);
    poly->SetVerts (vertices);
    poly->GetPointData ()->SetScalars (colors);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData (poly);
    mapper->SetColorModeToDirectScalars ();
    mapper->ScalarVisibilityOn ();
    vtkNew<vtkActor> actor;
    actor->SetMapper (mapper);
    actor->GetProperty ()->SetPointSize (static_cast<float> (options_.point_size));
    actor->GetProperty ()->LightingOff ();
    renderer->AddActor (actor);
  }

  // Parts: translucent surfaces in the colour of their label.
  const int n_eta = options_.surface_resolution_eta;
  const int n_omega = options_.surface_resolution_omega;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;
  for (const SuperquadricPart &part : parts_)
  {
    double rgb[3];
    toVtkColor (labelColor (part.label), rgb);
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> point_normals;
    point_normals->SetNumberOfComponents (3);
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkCellArray> lines;
    if (part.type == PartModelType::PLANE)
    {
      const std::array<Eigen::Vector3d, 4> corners = planeCorners (part.model);
      const Eigen::Vector3d normal = part.model.getRotation ().col (2);
      for (const Eigen::Vector3d &c : corners)
      {
        points->InsertNextPoint (c.x (), c.y (), c.z ());
        point_normals->InsertNextTuple3 (normal.x (), normal.y (), normal.z ());
      }
      const vtkIdType quad[4] = {0, 1, 2, 3};
      polys->InsertNextCell (4, quad);
      const vtkIdType loop[5] = {0, 1, 2, 3, 0};
      lines->InsertNextCell (5, loop);
    }
    else
    {
      tessellate (part.model, n_eta, n_omega, vertices, &normals);
      for (std::size_t i = 0; i < vertices.size (); ++i)
      {
        const Eigen::Vector3d &v = vertices[i];
        const Eigen::Vector3d &nv = normals[i];
        points->InsertNextPoint (v.x (), v.y (), v.z ());
        if (nv.allFinite ())
          point_normals->InsertNextTuple3 (nv.x (), nv.y (), nv.z ());
        else
          point_normals->InsertNextTuple3 (0.0, 0.0, 1.0);
      }
      for (int i = 0; i < n_eta; ++i)
        for (int j = 0; j < n_omega; ++j)
        {
          const vtkIdType a = static_cast<vtkIdType> (i) * n_omega + j;
          const vtkIdType b = static_cast<vtkIdType> (i) * n_omega + (j + 1) % n_omega;
          const vtkIdType c = static_cast<vtkIdType> (i + 1) * n_omega + (j + 1) % n_omega;
          const vtkIdType d = static_cast<vtkIdType> (i + 1) * n_omega + j;
          // Counter-clockwise seen from outside: east (omega) x north (eta) is the outward normal.
          if (i > 0)
          {
            const vtkIdType t0[3] = {a, b, c};
            polys->InsertNextCell (3, t0);
          }
          if (i + 1 < n_eta)
          {
            const vtkIdType t1[3] = {a, c, d};
            polys->InsertNextCell (3, t1);
          }
        }
    }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints (points);
    surface->SetPolys (polys);
    surface->GetPointData ()->SetNormals (point_normals);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData (surface);
    mapper->ScalarVisibilityOff ();
    vtkNew<vtkActor> actor;
    actor->SetMapper (mapper);
    vtkProperty *property = actor->GetProperty ();
    property->SetColor (rgb);
    property->SetOpacity (options_.surface_opacity);
    property->SetAmbient (0.25);
    property->SetDiffuse (0.75);
    property->SetSpecular (0.25);
    property->SetSpecularPower (20.0);
    property->BackfaceCullingOff ();
    renderer->AddActor (actor);

    if (lines->GetNumberOfCells () > 0)
    {
      vtkNew<vtkPolyData> outline;
      outline->SetPoints (points);
      outline->SetLines (lines);
      vtkNew<vtkPolyDataMapper> outline_mapper;
      outline_mapper->SetInputData (outline);
      outline_mapper->ScalarVisibilityOff ();
      vtkNew<vtkActor> outline_actor;
      outline_actor->SetMapper (outline_mapper);
      outline_actor->GetProperty ()->SetColor (0.7 * rgb[0], 0.7 * rgb[1], 0.7 * rgb[2]);
      outline_actor->GetProperty ()->SetLineWidth (2.0f);
      outline_actor->GetProperty ()->LightingOff ();
      renderer->AddActor (outline_actor);
    }
  }

  const Camera camera = getCamera ();
  Eigen::Vector3d d, u, r;
  if (!cameraBasis (camera, d, u, r))
  {
    error = "degenerate camera (position equals focal point, or view up parallel to the viewing direction)";
    return false;
  }
  vtkCamera *vtk_camera = renderer->GetActiveCamera ();
  vtk_camera->SetPosition (camera.position.data ());
  vtk_camera->SetFocalPoint (camera.focal_point.data ());
  vtk_camera->SetViewUp (u.data ());
  vtk_camera->SetViewAngle (camera.view_angle);
  renderer->ResetCameraClippingRange ();

  // Order-independent translucency: depth peeling needs alpha bit planes and no multisampling.
  renderer->SetUseDepthPeeling (true);
  renderer->SetMaximumNumberOfPeels (16);
  renderer->SetOcclusionRatio (0.0);

  vtkNew<ErrorObserver> observer;
  vtkNew<vtkRenderWindow> window;
  window->AddObserver (vtkCommand::ErrorEvent, observer);
  window->AddObserver (vtkCommand::ExitEvent, observer);
  window->SetDisplayId (x->display ());
  window->SetOffScreenRendering (1);
  window->SetMultiSamples (0);
  window->SetAlphaBitPlanes (1);
  window->SetSize (options_.width, options_.height);
  window->AddRenderer (renderer);
  // Window and context first, on their own, so that failures are reported before anything is drawn. (Not
  // vtkRenderWindow::SupportsOpenGL (): it probes with a second, unobserved window, which calls abort () when
  // GLX fails. XConnection::open () has checked GLX and context creation already; VTK reports an OpenGL older
  // than 3.2 as an ErrorEvent here.)
  auto *gl_window = vtkOpenGLRenderWindow::SafeDownCast (window);
  if (gl_window == nullptr)
  {
    error = "VTK has no OpenGL render window backend";
    return false;
  }
  // After each step: did the X connection fail, or did VTK report an error?
  auto step_failed = [&] (const char *x_message, const std::string &vtk_message) {
    x->sync ();
    if (x->failed ())
      error = x_failure (x_message);
    else if (observer->has_error)
      error = vtk_message + observer->message;
    else
      return false;
    return true;
  };
  gl_window->Initialize ();
  if (step_failed ("cannot render: the X display failed while setting up OpenGL",
                   "the X display does not provide a usable OpenGL (3.2 or newer) context: "))
    return false;
  window->Render ();
  if (step_failed ("VTK rendering failed", "VTK rendering failed: "))
    return false;

  vtkNew<vtkWindowToImageFilter> grab;
  grab->AddObserver (vtkCommand::ErrorEvent, observer);
  grab->SetInput (window);
  grab->SetInputBufferTypeToRGB ();
  grab->ReadFrontBufferOff ();
  grab->Update ();
  vtkImageData *frame = grab->GetOutput ();
  int dims[3] = {0, 0, 0};
  if (frame)
    frame->GetDimensions (dims);
  x->sync ();
  if (x->failed ())
  {
    error = x_failure ("could not read the rendered image back");
    return false;
  }
  if (observer->has_error || !frame || dims[0] != options_.width || dims[1] != options_.height ||
      frame->GetNumberOfScalarComponents () != 3 || frame->GetScalarType () != VTK_UNSIGNED_CHAR)
  {
    error = "could not read the rendered image back" + (observer->message.empty () ? std::string () :
                                                           ": " + observer->message);
    return false;
  }
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize (3 * static_cast<std::size_t> (image.width) * image.height);
  const auto *src = static_cast<const std::uint8_t *> (frame->GetScalarPointer ());
  const std::size_t row_bytes = 3 * static_cast<std::size_t> (image.width);
  // VTK's rows start at the bottom.
  for (int row = 0; row < image.height; ++row)
    std::memcpy (image.rgb.data () + row * row_bytes, src + (image.height - 1 - row) * row_bytes, row_bytes);
  return true;
}

bool
SceneRenderer::writePNG (const std::string &path, const Image &image, std::string &error)
{
  error.clear ();
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size () != 3 * static_cast<std::size_t> (image.width) * image.height)
  {
    error = "invalid image";
    return false;
  }
  vtkNew<vtkImageData> data;
  data->SetDimensions (image.width, image.height, 1);
  data->AllocateScalars (VTK_UNSIGNED_CHAR, 3);
  auto *dst = static_cast<std::uint8_t *> (data->GetScalarPointer ());
  const std::size_t row_bytes = 3 * static_cast<std::size_t> (image.width);
  for (int row = 0; row < image.height; ++row)
    std::memcpy (dst + (image.height - 1 - row) * row_bytes, image.rgb.data () + row * row_bytes, row_bytes);

  return writeFileAtomically (
      path,
      [&] (const std::string &tmp) {
        vtkNew<ErrorObserver> observer;
        vtkNew<vtkPNGWriter> writer;
        writer->AddObserver (vtkCommand::ErrorEvent, observer);
        writer->SetFileName (tmp.c_str ());
        writer->SetInputData (data);
        writer->Write ();
        if (observer->has_error || writer->GetErrorCode () != 0)
        {
          error = "could not write PNG file '" + path + "'" +
                  (observer->message.empty () ? std::string () : ": " + observer->message);
          return false;
        }
        return true;
      },
      error);
}

bool
SceneRenderer::renderToPNG (const std::string &path, std::string &error) const
{
  Image image;
  if (!renderToImage (image, error))
    return false;
  return writePNG (path, image, error);
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl

/*
 * Tests of the visualization library: offscreen rendering of a labelled cloud and its superquadrics to PNG.
 * Rendering tests are skipped (GTEST_SKIP) when no X display with GLX is available; ctest runs them under
 * xvfb-run when it is installed.
 */
#include <pcl/superquadric/common/superquadric_part.h>
#include <pcl/superquadric/common/surface_sampling.h>
#include <pcl/superquadric/visualization/display.h>
#include <pcl/superquadric/visualization/palette.h>
#include <pcl/superquadric/visualization/scene_renderer.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace sq = pcl::superquadric;
namespace sqv = pcl::superquadric::visualization;

namespace
{
const sqv::Color8 kWhite = {255, 255, 255};

/** Two superquadrics in front of a range sensor at the origin looking along +z. */
std::vector<sq::SuperquadricPart>
makeParts ()
{
  std::vector<sq::SuperquadricPart> parts (2);
  parts[0].model = sq::Superquadric (Eigen::Vector3d (0.3, 0.2, 0.25), 0.4, 0.5, Eigen::Vector3d (-0.45, 0.0, 3.0),
                                     sq::rotationFromEulerZYZ (Eigen::Vector3d (0.4, 0.3, 0.0)));
  parts[0].label = 1;
  parts[1].model = sq::Superquadric (Eigen::Vector3d (0.22, 0.22, 0.4), 1.0, 1.0, Eigen::Vector3d (0.45, 0.1, 3.2),
                                     sq::rotationFromEulerZYZ (Eigen::Vector3d (0.0, 1.2, 0.3)));
  parts[1].label = 2;
  return parts;
}

/** The sensor-facing half of each part's surface (labelled like the part) plus a grey (label 0) wall behind. */
pcl::PointCloud<pcl::PointXYZL>
makeCloud (const std::vector<sq::SuperquadricPart> &parts)
{
  pcl::PointCloud<pcl::PointXYZL> cloud;
  for (const sq::SuperquadricPart &part : parts)
    for (const sq::SurfaceSample &s : sq::sampleSurfaceUniform (part.model, 3000, 7 + part.label))
      if (s.normal.dot (s.point) < 0.0)
      {
        pcl::PointXYZL p;
        p.x = static_cast<float> (s.point.x ());
        p.y = static_cast<float> (s.point.y ());
        p.z = static_cast<float> (s.point.z ());
        p.label = part.label;
        cloud.push_back (p);
      }
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 40; ++j)
    {
      pcl::PointXYZL p;
      p.x = -1.2f + 2.4f * i / 60.0f;
      p.y = -0.8f + 1.6f * j / 40.0f;
      p.z = 4.0f;
      p.label = 0;
      cloud.push_back (p);
    }
  return cloud;
}

std::filesystem::path
makeTempDir ()
{
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path () / ("pcl_sq_test_render_" + std::to_string (::getpid ()));
  std::filesystem::create_directories (dir);
  return dir;
}

/** PNG read back with VTK; rows from the top. */
sqv::Image
readPNG (const std::string &path)
{
  sqv::Image image;
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile (path.c_str ()))
    return image;
  reader->SetFileName (path.c_str ());
  reader->Update ();
  vtkImageData *data = reader->GetOutput ();
  int dims[3];
  data->GetDimensions (dims);
  const int channels = data->GetNumberOfScalarComponents ();
  if (data->GetScalarType () != VTK_UNSIGNED_CHAR || channels < 3)
    return image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize (3 * static_cast<std::size_t> (image.width) * image.height);
  const auto *src = static_cast<const unsigned char *> (data->GetScalarPointer ());
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col)
      for (int k = 0; k < 3; ++k)
        image.rgb[3 * (static_cast<std::size_t> (row) * image.width + col) + k] =
            src[channels * (static_cast<std::size_t> (image.height - 1 - row) * image.width + col) + k];
  return image;
}

bool
near (const sqv::Color8 &a, const sqv::Color8 &b, int tolerance)
{
  for (int k = 0; k < 3; ++k)
    if (std::abs (static_cast<int> (a[k]) - static_cast<int> (b[k])) > tolerance)
      return false;
  return true;
}

/** A private Xvfb for one test, started with -displayfd so that it picks a free display number itself (no race
  * with xvfb-run -a). Like xvfb-run's servers it resets whenever its last client disconnects. */
class PrivateXvfb
{
public:
  PrivateXvfb () = default;
  PrivateXvfb (const PrivateXvfb &) = delete;
  PrivateXvfb &
  operator= (const PrivateXvfb &) = delete;
  ~PrivateXvfb () { stop (); }

  /** Start the server; false (with the reason) when Xvfb is not installed or does not come up. */
  bool
  start (std::string &why)
  {
    int fds[2];
    if (::pipe (fds) != 0)
    {
      why = "pipe failed";
      return false;
    }
    const std::string fd = std::to_string (fds[1]);
    std::vector<std::string> args = {"Xvfb", "-displayfd", fd, "-screen", "0", "640x480x24", "-nolisten", "tcp"};
    std::vector<char *> argv;
    for (std::string &a : args)
      argv.push_back (a.data ());
    argv.push_back (nullptr);
    pid_ = ::fork ();
    if (pid_ == 0)
    {
      ::close (fds[0]);
      const int null = ::open ("/dev/null", O_RDWR);
      if (null >= 0)
      {
        ::dup2 (null, 0);
        ::dup2 (null, 1);
        ::dup2 (null, 2);
      }
      ::execvp ("Xvfb", argv.data ());
      ::_exit (127);
    }
    ::close (fds[1]);
    if (pid_ < 0)
    {
      ::close (fds[0]);
      why = "fork failed";
      return false;
    }
    // The server writes its display number when it accepts connections (EOF: it could not start).
    std::string number;
    const auto deadline = std::chrono::steady_clock::now () + std::chrono::seconds (30);
    char c = 0;
    while (std::chrono::steady_clock::now () < deadline)
    {
      pollfd p {fds[0], POLLIN, 0};
      if (::poll (&p, 1, 100) <= 0)
        continue;
      const ssize_t n = ::read (fds[0], &c, 1);
      if (n <= 0 || c == '\n')
        break;
      number += c;
    }
    ::close (fds[0]);
    if (number.empty () || c != '\n')
    {
      stop ();
      why = "could not start Xvfb (not installed?)";
      return false;
    }
    display_ = ":" + number;
    return true;
  }

  /** Terminate the server (as xvfb-run does when its command ends) and reap it (it removes its socket). */
  void
  stop ()
  {
    if (pid_ > 0)
    {
      ::kill (pid_, SIGTERM);
      ::waitpid (pid_, nullptr, 0);
    }
    pid_ = -1;
  }

  /** Terminate the server after \a delay_ms from a forked process (a thread would make this process
    * multi-threaded, which changes how SceneRenderer renders); returns that process, to be reaped. */
  pid_t
  terminateLater (int delay_ms) const
  {
    const pid_t server = pid_;
    const pid_t killer = ::fork ();
    if (killer == 0)
    {
      ::usleep (static_cast<useconds_t> (delay_ms) * 1000u);
      ::kill (server, SIGTERM);
      ::_exit (0);
    }
    return killer;
  }

  const std::string &
  display () const { return display_; }

private:
  pid_t pid_ {-1};
  std::string display_;
};

/** Sets DISPLAY for a scope. */
class ScopedDisplay
{
public:
  explicit ScopedDisplay (const std::string &display)
  {
    const char *old = std::getenv ("DISPLAY");
    had_ = old != nullptr;
    if (had_)
      old_ = old;
    ::setenv ("DISPLAY", display.c_str (), 1);
  }
  ~ScopedDisplay ()
  {
    if (had_)
      ::setenv ("DISPLAY", old_.c_str (), 1);
    else
      ::unsetenv ("DISPLAY");
  }

private:
  bool had_ {false};
  std::string old_;
};

/** Keeps a second, idle thread alive for a scope: SceneRenderer then renders in this process (no fork ()). */
class ExtraThread
{
public:
  ExtraThread ()
      : thread_ ([this] {
          std::unique_lock<std::mutex> lock (mutex_);
          released_.wait (lock, [this] { return done_; });
        })
  {}
  ~ExtraThread ()
  {
    {
      std::lock_guard<std::mutex> lock (mutex_);
      done_ = true;
    }
    released_.notify_one ();
    thread_.join ();
  }

private:
  std::mutex mutex_;
  std::condition_variable released_;
  bool done_ {false};
  std::thread thread_;
};

#define SKIP_WITHOUT_DISPLAY()                                                                              \
  do                                                                                                        \
  {                                                                                                         \
    std::string why;                                                                                        \
    if (!sqv::displayAvailable (why))                                                                       \
      GTEST_SKIP () << "no X display for OpenGL rendering (" << why << "); run under `xvfb-run -a`";        \
  } while (false)
} // namespace

TEST (Palette, DeterministicAndDistinct)
{
  EXPECT_EQ (sqv::labelColor (0), (sqv::Color8 {150, 150, 150}));
  std::set<sqv::Color8> seen;
  for (std::uint32_t l = 1; l <= sqv::kLabelPaletteSize; ++l)
  {
    EXPECT_NE (sqv::labelColor (l), sqv::labelColor (0));
    seen.insert (sqv::labelColor (l));
  }
  EXPECT_EQ (seen.size (), sqv::kLabelPaletteSize);
  EXPECT_EQ (sqv::labelColor (1), sqv::labelColor (1 + sqv::kLabelPaletteSize));
  EXPECT_NE (sqv::depthColor (0.0), sqv::depthColor (1.0));
}

TEST (SceneRenderer, RejectsCloudWithoutXYZ)
{
  pcl::PointCloud<pcl::Normal> normals;
  normals.push_back (pcl::Normal (0.0f, 0.0f, 1.0f));
  sqv::SceneRenderer renderer;
  std::string error;
  EXPECT_FALSE (renderer.addCloud (normals, &error));
  EXPECT_FALSE (error.empty ());
  EXPECT_EQ (renderer.getPointCount (), 0u);
}

TEST (SceneRenderer, DefaultCameraFramesTheScene)
{
  const std::vector<sq::SuperquadricPart> parts = makeParts ();
  const pcl::PointCloud<pcl::PointXYZL> cloud = makeCloud (parts);
  sqv::RenderOptions options;
  options.width = 400;
  options.height = 300;
  sqv::SceneRenderer renderer (options);
  ASSERT_TRUE (renderer.addCloud (cloud));
  renderer.addParts (parts);
  EXPECT_EQ (renderer.getPointCount (), cloud.size ());
  EXPECT_EQ (renderer.getPartCount (), 2u);

  // Sensor at the origin, looking along +z with y down: the part at negative x is on the left.
  const sqv::Camera camera = renderer.getCamera ();
  EXPECT_GT ((camera.focal_point - camera.position).normalized ().z (), 0.99);
  Eigen::Vector2d left, right;
  ASSERT_TRUE (renderer.projectToPixel (parts[0].model.getTranslation (), left));
  ASSERT_TRUE (renderer.projectToPixel (parts[1].model.getTranslation (), right));
  EXPECT_LT (left.x (), right.x ());
  EXPECT_GT (right.y (), left.y ()); // y = 0.1 is below y = 0

  // Everything inside the image, and the scene is not tiny.
  double min_x = 1e9, max_x = -1e9;
  for (const pcl::PointXYZL &p : cloud)
  {
    Eigen::Vector2d px;
    ASSERT_TRUE (sqv::SceneRenderer::projectToPixel (camera, options.width, options.height,
                                                     p.getVector3fMap ().cast<double> (), px));
    EXPECT_GE (px.x (), 0.0);
    EXPECT_LE (px.x (), options.width);
    EXPECT_GE (px.y (), 0.0);
    EXPECT_LE (px.y (), options.height);
    min_x = std::min (min_x, px.x ());
    max_x = std::max (max_x, px.x ());
  }
  EXPECT_GT (max_x - min_x, 0.7 * options.width);
}

TEST (SceneRenderer, NoDisplayIsAnErrorNotACrash)
{
  const char *display = std::getenv ("DISPLAY");
  const std::string saved = display ? display : "";
  ::unsetenv ("DISPLAY");
  std::string why;
  EXPECT_FALSE (sqv::displayAvailable (why));
  EXPECT_NE (why.find ("DISPLAY"), std::string::npos);

  sqv::SceneRenderer renderer;
  renderer.addParts (makeParts ());
  const std::filesystem::path dir = makeTempDir ();
  const std::string png = (dir / "no_display.png").string ();
  std::string error;
  EXPECT_FALSE (renderer.renderToPNG (png, error));
  EXPECT_NE (error.find ("display"), std::string::npos) << error;
  EXPECT_FALSE (std::filesystem::exists (png));
  if (display)
    ::setenv ("DISPLAY", saved.c_str (), 1);
  std::filesystem::remove_all (dir);
}

TEST (SceneRenderer, RendersCloudAndSuperquadricsToPNG)
{
  SKIP_WITHOUT_DISPLAY ();
  const std::vector<sq::SuperquadricPart> parts = makeParts ();
  const pcl::PointCloud<pcl::PointXYZL> cloud = makeCloud (parts);
  sqv::RenderOptions options;
  options.width = 320;
  options.height = 240;
  options.point_size = 3.0;
  sqv::SceneRenderer renderer (options);
  ASSERT_TRUE (renderer.addCloud (cloud));
  renderer.addParts (parts);

  const std::filesystem::path dir = makeTempDir ();
  const std::string png = (dir / "scene.png").string ();
  std::string error;
  ASSERT_TRUE (renderer.renderToPNG (png, error)) << error;
  ASSERT_TRUE (std::filesystem::exists (png));
  EXPECT_GT (std::filesystem::file_size (png), 0u);
  // Atomic write: no temporary file is left behind.
  std::size_t files = 0;
  for (const auto &entry : std::filesystem::directory_iterator (dir))
  {
    (void) entry;
    ++files;
  }
  EXPECT_EQ (files, 1u);

  const sqv::Image image = readPNG (png);
  ASSERT_EQ (image.width, options.width);
  ASSERT_EQ (image.height, options.height);

  // Not blank: at least two distinct colours besides the (white) background, and the grey of label 0 (the
  // unlit, opaque wall points) is there exactly.
  std::set<sqv::Color8> colours;
  bool grey_found = false;
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col)
    {
      const sqv::Color8 c = image.at (col, row);
      if (c == kWhite)
        continue;
      colours.insert (c);
      grey_found = grey_found || near (c, sqv::labelColor (0), 2);
    }
  EXPECT_GE (colours.size (), 2u);
  EXPECT_TRUE (grey_found);

  // Each superquadric covers the pixels around its projected centre, in a colour dominated by its label's:
  // label 1 is red, label 2 is blue.
  const int dominant[2] = {0, 2};
  for (std::size_t i = 0; i < parts.size (); ++i)
  {
    Eigen::Vector2d px;
    ASSERT_TRUE (renderer.projectToPixel (parts[i].model.getTranslation (), px));
    const int c0 = static_cast<int> (px.x ());
    const int r0 = static_cast<int> (px.y ());
    ASSERT_TRUE (c0 >= 3 && c0 < image.width - 3 && r0 >= 3 && r0 < image.height - 3);
    double sum[3] = {0.0, 0.0, 0.0};
    int n = 0;
    for (int dr = -3; dr <= 3; ++dr)
      for (int dc = -3; dc <= 3; ++dc)
      {
        const sqv::Color8 c = image.at (c0 + dc, r0 + dr);
        EXPECT_NE (c, kWhite) << "part " << i << " pixel (" << c0 + dc << ", " << r0 + dr << ") is background";
        for (int k = 0; k < 3; ++k)
          sum[k] += c[k];
        ++n;
      }
    const int k = dominant[i];
    EXPECT_GT (sum[k], sum[(k + 1) % 3]) << "part " << i;
    EXPECT_GT (sum[k], sum[(k + 2) % 3]) << "part " << i;
  }
  std::filesystem::remove_all (dir);
}

TEST (SceneRenderer, RendersPlanePartsAndEmptyScenes)
{
  SKIP_WITHOUT_DISPLAY ();
  sq::SuperquadricPart plane;
  plane.type = sq::PartModelType::PLANE;
  plane.label = 3;
  plane.model = sq::Superquadric (Eigen::Vector3d (0.5, 0.3, 0.0), 1.0, 1.0, Eigen::Vector3d (0.0, 0.0, 2.0));
  sqv::RenderOptions options;
  options.width = 160;
  options.height = 120;
  sqv::SceneRenderer renderer (options);
  renderer.addParts ({plane});
  ASSERT_EQ (renderer.getPartCount (), 1u);
  sqv::Image image;
  std::string error;
  ASSERT_TRUE (renderer.renderToImage (image, error)) << error;
  EXPECT_NE (image.at (options.width / 2, options.height / 2), kWhite);

  sqv::SceneRenderer empty (options);
  ASSERT_TRUE (empty.renderToImage (image, error)) << error;
  EXPECT_EQ (image.at (options.width / 2, options.height / 2), kWhite);
}

// An X server started without -noreset (xvfb-run's default) resets whenever its last client disconnects and
// drops the connections that arrive during the reset. Checking the display, closing the check's connection and
// connecting again for rendering used to hit that window often (very often on a loaded machine), and then VTK
// aborted the process ("bad X server connection ... Aborting"). Back-to-back checks and renders must all work.
TEST (SceneRenderer, SurvivesXServerResets)
{
  SKIP_WITHOUT_DISPLAY ();
  PrivateXvfb server;
  std::string why;
  std::unique_ptr<ScopedDisplay> scoped;
  if (server.start (why)) // else the current display, however it was started
    scoped = std::make_unique<ScopedDisplay> (server.display ());
  sqv::RenderOptions options;
  options.width = 48;
  options.height = 32;
  options.surface_resolution_eta = 8;
  options.surface_resolution_omega = 12;
  sqv::SceneRenderer renderer (options);
  renderer.addParts (makeParts ());
  for (int i = 0; i < 8; ++i)
  {
    // Every other round with a second thread alive, i.e. rendering in this process rather than in a child.
    const std::unique_ptr<ExtraThread> extra = i % 2 ? std::make_unique<ExtraThread> () : nullptr;
    ASSERT_TRUE (sqv::displayAvailable (why)) << "check " << i << ": " << why;
    sqv::Image image;
    std::string error;
    ASSERT_TRUE (renderer.renderToImage (image, error)) << "render " << i << ": " << error;
    EXPECT_EQ (image.width, options.width);
  }
}

/** Whether \a program is an executable on PATH. */
bool
onPath (const std::string &program)
{
  const char *path = std::getenv ("PATH");
  std::string entries = path ? path : "";
  std::string::size_type start = 0;
  while (start <= entries.size ())
  {
    std::string::size_type end = entries.find (':', start);
    if (end == std::string::npos)
      end = entries.size ();
    const std::string dir = entries.substr (start, end - start);
    if (::access (((dir.empty () ? "." : dir) + "/" + program).c_str (), X_OK) == 0)
      return true;
    start = end + 1;
  }
  return false;
}

/** The body of LostDisplayIsAnErrorNotACrash, run in a fresh process; exits 0 when all went as expected. Each
  * round starts a private Xvfb and terminates it (from a forked process, not a thread, so that this process
  * stays single-threaded and renders in child processes) a little after rendering starts. */
[[noreturn]] void
lostDisplayScenario ()
{
  const std::vector<sq::SuperquadricPart> parts = makeParts ();
  const pcl::PointCloud<pcl::PointXYZL> cloud = makeCloud (parts);
  sqv::RenderOptions options;
  options.width = 640;
  options.height = 480;
  options.surface_resolution_eta = 160;
  options.surface_resolution_omega = 320;
  sqv::SceneRenderer renderer (options);
  int problems = 0;
  const auto problem = [&problems] (const std::string &what) {
    std::cerr << "PROBLEM: " << what << std::endl;
    ++problems;
  };
  if (!renderer.addCloud (cloud))
    problem ("addCloud failed");
  renderer.addParts (parts);

  int rendered = 0;
  for (const int delay_ms : {-1, 0, 2, 5, 10, 20, 40, 80, 160, 320})
  {
    PrivateXvfb server;
    std::string why;
    if (!server.start (why))
    {
      problem (why);
      break;
    }
    ScopedDisplay scoped (server.display ());
    const pid_t killer = delay_ms >= 0 ? server.terminateLater (delay_ms) : -1;
    sqv::Image image;
    std::string error;
    const bool ok = renderer.renderToImage (image, error);
    if (killer > 0)
      ::waitpid (killer, nullptr, 0);
    if (ok)
    {
      ++rendered;
      if (image.width != options.width || image.rgb.size () != 3u * options.width * options.height)
        problem ("wrong image size");
    }
    else if (error.empty ())
      problem ("failed without an error message");
    else
      std::cerr << "server terminated after " << delay_ms << " ms: " << error << std::endl;
    if (delay_ms < 0 && !ok)
      problem ("rendering on the private Xvfb failed: " + error);
    server.stop ();

    // The server is gone now: an error, not a retry loop or a crash. (Unless a concurrent process, e.g. another
    // test_render run by hand, has started a server with the same display number meanwhile: then anything but a
    // crash or an error without a message is fine.)
    const std::string socket = "/tmp/.X11-unix/X" + server.display ().substr (1);
    struct stat socket_status {};
    bool reused = ::stat (socket.c_str (), &socket_status) == 0;
    const auto start = std::chrono::steady_clock::now ();
    const bool rendered_again = renderer.renderToImage (image, error);
    reused = reused || ::stat (socket.c_str (), &socket_status) == 0;
    if (!rendered_again && error.empty ())
      problem ("failed without an error message after the server ended");
    if (!reused)
    {
      if (rendered_again)
        problem ("rendered without a server");
      else if (error.find ("display") == std::string::npos && error.find ("X server") == std::string::npos)
        problem ("unexpected error without a server: " + error);
      if (std::chrono::steady_clock::now () - start > std::chrono::seconds (3))
        problem ("slow error without a server");
    }
  }
  std::cerr << rendered << " render(s) finished before the server went away" << std::endl;
  std::exit (problems == 0 ? 0 : 1);
}

// The X server going away before or while rendering (killed, or its xvfb-run ended) is an error, never a crash:
// no Xlib exit (1) on the I/O error, no VTK abort (), no crash in the GL driver. Runs in a fresh process (a
// "threadsafe" death test re-executes this binary): earlier tests may have left threads behind (VTK's TBB
// workers), and in a multi-threaded process rendering is not isolated in a child process.
TEST (SceneRenderer, LostDisplayIsAnErrorNotACrash)
{
  if (!onPath ("Xvfb"))
  {
    // Not GTEST_SKIP (): ctest would report the whole test_render as skipped.
    std::cout << "[          ] Xvfb is not installed: not checked\n";
    return;
  }
  GTEST_FLAG_SET (death_test_style, "threadsafe");
  EXPECT_EXIT (lostDisplayScenario (), ::testing::ExitedWithCode (0), "render\\(s\\) finished");
}

namespace
{
/** Renders makeParts () at \a width x \a height in this process (an extra thread is alive, so no fork ()). */
bool
renderPartsInThisProcess (int width, int height, sqv::Image &image, std::string &error)
{
  sqv::RenderOptions options;
  options.width = width;
  options.height = height;
  sqv::SceneRenderer renderer (options);
  renderer.addParts (makeParts ());
  ExtraThread extra;
  return renderer.renderToImage (image, error);
}
} // namespace

// With other threads running, rendering happens in this process (no fork ()): it must work there too.
TEST (SceneRenderer, RendersInMultiThreadedProcess)
{
  SKIP_WITHOUT_DISPLAY ();
  sqv::Image image;
  std::string error;
  ASSERT_TRUE (renderPartsInThisProcess (160, 120, image, error)) << error;
  ASSERT_EQ (image.width, 160);
  std::size_t drawn = 0;
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col)
      drawn += image.at (col, row) != kWhite ? 1 : 0;
  EXPECT_GT (drawn, 100u);
}

/** The files mapped into this process whose names contain \a part (from /proc/self/maps). */
std::set<std::string>
mappedFilesContaining (const std::string &part)
{
  std::set<std::string> files;
  std::ifstream maps ("/proc/self/maps");
  std::string line;
  while (std::getline (maps, line))
  {
    const std::string::size_type slash = line.find ('/');
    if (slash == std::string::npos)
      continue;
    const std::string file = line.substr (slash);
    if (file.find (part) != std::string::npos)
      files.insert (file);
  }
  return files;
}

/** Mesa's GLX unloads its DRI driver when the display is closed; the driver's process-wide state (e.g. a 10 MB
  * executable-memory heap) was then orphaned by every in-process render. The library keeps the driver loaded:
  * it must still be mapped after the render, whose X connection is closed by then. */
TEST (SceneRenderer, KeepsMesaDriverLoadedAfterInProcessRender)
{
  SKIP_WITHOUT_DISPLAY ();
  sqv::Image image;
  std::string error;
  ASSERT_TRUE (renderPartsInThisProcess (48, 32, image, error)) << error;
  if (mappedFilesContaining ("/libGLX_mesa.so").empty ())
    GTEST_SKIP () << "the display's GLX vendor is not Mesa";
  EXPECT_FALSE (mappedFilesContaining ("_dri.so").empty ()) << "Mesa's DRI driver was unloaded after the render";
}

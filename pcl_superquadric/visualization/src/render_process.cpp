/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Process isolation of SceneRenderer: renderToImage () checks the options and the display, then renders in a
 * child process (when fork () is safe) that sends back the image or the error.
 */
#include <pcl/superquadric/visualization/scene_renderer.h>

#include <algorithm>
#include <cerrno>
#include <type_traits>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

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
constexpr int kMaxImageSize = 16384;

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

} // namespace visualization
} // namespace superquadric
} // namespace pcl

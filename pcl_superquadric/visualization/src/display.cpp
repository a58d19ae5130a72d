/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/visualization/display.h>

#include "x_connection.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <dlfcn.h>
#include <link.h>
#include <sys/stat.h>

// Xlib defines macros (Bool, Status, None, Success, ...) that clash with PCL, Eigen and VTK: keep it last and
// in this translation unit only.
#include <GL/glx.h>
#include <X11/Xlib.h>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace
{
using Clock = std::chrono::steady_clock;

/** How long to keep retrying a display that refuses connections while its server still exists. An X server
  * without -noreset resets when its last client disconnects and drops the connections that arrive meanwhile;
  * that takes well under a second even on a loaded machine (measured: < 0.2 s with three busy loops on two
  * cores). */
constexpr std::chrono::milliseconds kLocalRetryBudget {5000};
constexpr std::chrono::milliseconds kRemoteRetryBudget {1000};
constexpr std::chrono::milliseconds kFirstRetryDelay {10};
constexpr std::chrono::milliseconds kMaxRetryDelay {250};
/** Protocol errors kept verbatim per connection (the count is kept for all). */
constexpr int kMaxErrorMessages = 3;

/** What the error handlers recorded for one of our connections. */
struct ConnectionState
{
  /** While probing GLX (context creation may legitimately fail), protocol errors are not recorded. */
  bool probing {true};
  bool lost {false};
  int error_count {0};
  std::string messages;
};

std::mutex state_mutex;                           // guards the three below
std::map<Display *, ConnectionState> connections; // our open connections
XErrorHandler previous_error_handler = nullptr;
XIOErrorHandler previous_io_error_handler = nullptr;

std::mutex install_mutex; // serialises installHandlers ()

/** Protocol error handler: records errors on our connections (Xlib's default would print and exit (1)), passes
  * the others on to the handler that was installed before. Returning from it is allowed by Xlib. */
int
onXError (Display *display, XErrorEvent *event)
{
  char text[256] = "unknown error";
  XGetErrorText (display, event->error_code, text, sizeof (text));
  XErrorHandler previous = nullptr;
  {
    std::lock_guard<std::mutex> lock (state_mutex);
    const auto it = connections.find (display);
    if (it != connections.end ())
    {
      ConnectionState &state = it->second;
      if (!state.probing)
      {
        if (++state.error_count <= kMaxErrorMessages)
        {
          if (!state.messages.empty ())
            state.messages += "; ";
          state.messages += std::string ("X error ") + text + " (request " +
                            std::to_string (static_cast<int> (event->request_code)) + "." +
                            std::to_string (static_cast<int> (event->minor_code)) + ")";
        }
      }
      return 0;
    }
    previous = previous_error_handler;
  }
  return previous ? previous (display, event) : 0;
}

/** I/O error handler (the server closed the connection): marks our connections lost and returns; the exit
  * handler below then returns too, and Xlib turns the connection into a dead one whose calls fail instead of
  * exiting the process. Other connections go to the previous handler (by default: message and exit (1)). */
int
onXIOError (Display *display)
{
  XIOErrorHandler previous = nullptr;
  {
    std::lock_guard<std::mutex> lock (state_mutex);
    const auto it = connections.find (display);
    if (it != connections.end ())
    {
      it->second.lost = true;
      return 0;
    }
    previous = previous_io_error_handler;
  }
  return previous ? previous (display) : 0;
}

/** Per-connection exit handler after an I/O error (libX11 >= 1.7): return instead of exit (1). */
void
onXIOErrorExit (Display *, void *)
{}

/** Install our handlers (again, if someone replaced them), keeping the replaced ones to chain to. */
void
installHandlers ()
{
  std::lock_guard<std::mutex> install_lock (install_mutex);
  const XErrorHandler previous = XSetErrorHandler (onXError);
  const XIOErrorHandler previous_io = XSetIOErrorHandler (onXIOError);
  std::lock_guard<std::mutex> lock (state_mutex);
  if (previous != onXError)
    previous_error_handler = previous;
  if (previous_io != onXIOError)
    previous_io_error_handler = previous_io;
}

void
registerConnection (Display *display)
{
  std::lock_guard<std::mutex> lock (state_mutex);
  connections[display] = ConnectionState ();
}

void
unregisterConnection (Display *display)
{
  std::lock_guard<std::mutex> lock (state_mutex);
  connections.erase (display);
}

ConnectionState
connectionState (Display *display)
{
  std::lock_guard<std::mutex> lock (state_mutex);
  const auto it = connections.find (display);
  return it != connections.end () ? it->second : ConnectionState ();
}

/** Whether a failed connection to \a name may succeed on a retry: always for non-local displays; for a local
  * one (":N", ":N.S", "unix:N") only while its server's socket exists, so that a display without a server
  * fails at once. */
bool
serverMayExist (const std::string &name, bool &local)
{
  local = false;
  const std::string::size_type colon = name.rfind (':');
  if (colon == std::string::npos)
    return true;
  const std::string host = name.substr (0, colon);
  if (!host.empty () && host != "unix")
    return true;
  std::string number;
  for (std::string::size_type i = colon + 1; i < name.size () && std::isdigit (static_cast<unsigned char> (name[i]));
       ++i)
    number += name[i];
  if (number.empty ())
    return true;
  local = true;
  struct stat st {};
  return ::stat (("/tmp/.X11-unix/X" + number).c_str (), &st) == 0;
}

/** XOpenDisplay with retries while the failure may be transient (see kLocalRetryBudget). */
Display *
openWithRetry (const std::string &name, std::string &why)
{
  const Clock::time_point start = Clock::now ();
  std::chrono::milliseconds delay = kFirstRetryDelay;
  int attempts = 0;
  for (;;)
  {
    ++attempts;
    Display *display = XOpenDisplay (nullptr);
    if (display != nullptr)
      return display;
    bool local = false;
    if (!serverMayExist (name, local))
      break;
    const Clock::time_point deadline = start + (local ? kLocalRetryBudget : kRemoteRetryBudget);
    if (Clock::now () + delay > deadline)
      break;
    std::this_thread::sleep_for (delay);
    delay = std::min (2 * delay, kMaxRetryDelay);
  }
  why = "cannot open the X display '" + name + "'";
  if (attempts > 1)
  {
    const double seconds = std::chrono::duration<double> (Clock::now () - start).count ();
    why += " (" + std::to_string (attempts) + " attempts in " + std::to_string (seconds).substr (0, 4) + " s)";
  }
  return nullptr;
}

/** GLX checks on an open connection, so that VTK (which aborts on these failures) never meets them: GLX 1.3, an
  * RGBA window fbconfig with depth and alpha (what vtkXOpenGLRenderWindow asks for), and a context created as
  * VTK creates it (OpenGL 3.2 through glXCreateContextAttribsARB, else a legacy context). */
bool
checkGLX (Display *display, const std::string &name, std::string &why)
{
  const std::string where = "the X display '" + name + "'";
  int error_base = 0;
  int event_base = 0;
  if (!glXQueryExtension (display, &error_base, &event_base))
  {
    why = where + " has no GLX (OpenGL) extension";
    return false;
  }
  int major = 0;
  int minor = 0;
  if (!glXQueryVersion (display, &major, &minor) || major < 1 || (major == 1 && minor < 3))
  {
    why = where + " has GLX " + std::to_string (major) + "." + std::to_string (minor) + ", 1.3 is needed";
    return false;
  }
  const int attributes[] = {GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT, GLX_RENDER_TYPE, GLX_RGBA_BIT, GLX_RED_SIZE, 1,
                            GLX_GREEN_SIZE, 1, GLX_BLUE_SIZE, 1, GLX_DEPTH_SIZE, 1, GLX_ALPHA_SIZE, 1, None};
  int count = 0;
  GLXFBConfig *configs = glXChooseFBConfig (display, DefaultScreen (display), attributes, &count);
  if (configs == nullptr || count < 1)
  {
    if (configs != nullptr)
      XFree (configs);
    why = where + " offers no RGBA GLX visual with depth and alpha buffers";
    return false;
  }
  const GLXFBConfig config = configs[0];
  XFree (configs);
  XVisualInfo *visual = glXGetVisualFromFBConfig (display, config);
  if (visual == nullptr)
  {
    why = where + " has no X visual for its GLX framebuffer configuration";
    return false;
  }
  XFree (visual);

  GLXContext context = nullptr;
  const auto create_context_attribs = reinterpret_cast<PFNGLXCREATECONTEXTATTRIBSARBPROC> (
      glXGetProcAddressARB (reinterpret_cast<const GLubyte *> ("glXCreateContextAttribsARB")));
  if (create_context_attribs != nullptr)
  {
    const int context_attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB, 3, GLX_CONTEXT_MINOR_VERSION_ARB, 2, None};
    context = create_context_attribs (display, config, nullptr, True, context_attributes);
    XSync (display, False);
  }
  if (context == nullptr)
  {
    context = glXCreateNewContext (display, config, GLX_RGBA_TYPE, nullptr, True);
    XSync (display, False);
  }
  if (context == nullptr)
  {
    why = "cannot create an OpenGL context on " + where;
    return false;
  }
  glXDestroyContext (display, context);
  XSync (display, False);
  return true;
}
/** The loaded Mesa DRI drivers (file names ending in "_dri.so"), found with dl_iterate_phdr (). */
int
collectDriDriver (struct dl_phdr_info *info, std::size_t, void *data)
{
  const std::string name = info->dlpi_name != nullptr ? info->dlpi_name : "";
  const std::string suffix = "_dri.so";
  if (name.size () > suffix.size () && name.compare (name.size () - suffix.size (), suffix.size (), suffix) == 0)
    static_cast<std::vector<std::string> *> (data)->push_back (name);
  return 0;
}

/** Keep the Mesa DRI driver that GLX loaded for this connection loaded until the process exits.
  *
  * Mesa's GLX unloads (dlclose) the driver when the last display using it is closed, and loads it again on the
  * next connection. The driver (Mesa 22.3, swrast_dri.so) keeps process-wide state that it never frees, e.g.
  * the heap of executable memory for its generated vertex-translation code (a 10 MB read-write-execute mapping
  * and its bookkeeping, allocated on the first draw): each unload orphaned that state, so every render in this
  * process leaked it, and LeakSanitizer reported the bookkeeping (2 x 56 bytes per render) with stacks inside a
  * library no longer loaded. Marked RTLD_NODELETE, the driver stays loaded and its state reachable; it is
  * loaded once per process. RTLD_NOLOAD: only drivers already loaded are touched. */
void
pinLoadedDriDrivers ()
{
  std::vector<std::string> drivers;
  dl_iterate_phdr (collectDriDriver, &drivers); // dlopen () only after the iteration (loader locks)
  for (const std::string &driver : drivers)
  {
    void *handle = ::dlopen (driver.c_str (), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    if (handle != nullptr)
      ::dlclose (handle); // drops our reference; RTLD_NODELETE stays
  }
}
} // namespace

namespace detail
{
std::unique_ptr<XConnection>
XConnection::open (std::string &why)
{
  why.clear ();
  const char *name = std::getenv ("DISPLAY");
  if (name == nullptr || *name == '\0')
  {
    why = "the DISPLAY environment variable is not set";
    return nullptr;
  }
  installHandlers ();
  Display *display = openWithRetry (name, why);
  if (display == nullptr)
    return nullptr;
  registerConnection (display);
  XSetIOErrorExitHandler (display, onXIOErrorExit, nullptr);
  std::unique_ptr<XConnection> connection (new XConnection (display));
  const bool usable = checkGLX (display, name, why);
  const ConnectionState state = connectionState (display);
  if (state.lost)
  {
    why = std::string ("the X server of display '") + name + "' closed the connection";
    return nullptr;
  }
  if (!usable)
    return nullptr;
  pinLoadedDriDrivers (); // checkGLX () created a context: GLX has loaded the driver
  std::lock_guard<std::mutex> lock (state_mutex);
  connections[display] = ConnectionState ();
  connections[display].probing = false;
  return connection;
}

XConnection::~XConnection ()
{
  auto *display = static_cast<Display *> (display_);
  // Errors reported while closing still reach our handlers; a lost connection is only freed.
  XCloseDisplay (display);
  unregisterConnection (display);
}

void
XConnection::sync ()
{
  auto *display = static_cast<Display *> (display_);
  if (!connectionState (display).lost)
    XSync (display, False);
}

bool
XConnection::lost () const
{
  return connectionState (static_cast<Display *> (display_)).lost;
}

bool
XConnection::failed () const
{
  const ConnectionState state = connectionState (static_cast<Display *> (display_));
  return state.lost || state.error_count > 0;
}

std::string
XConnection::errors () const
{
  const ConnectionState state = connectionState (static_cast<Display *> (display_));
  std::string text;
  if (state.lost)
    text = "the connection to the X server was lost (the server exited or was killed)";
  if (state.error_count > 0)
  {
    if (!text.empty ())
      text += "; ";
    text += state.messages;
    if (state.error_count > kMaxErrorMessages)
      text += "; " + std::to_string (state.error_count - kMaxErrorMessages) + " more X error(s)";
  }
  return text;
}
} // namespace detail

bool
displayAvailable (std::string &why)
{
  return detail::XConnection::open (why) != nullptr;
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl

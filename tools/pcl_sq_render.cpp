/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_sq_render: render a (segmented) cloud and its superquadric parts offscreen to a PNG image.
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/visualization/display.h>
#include <pcl/superquadric/visualization/scene_renderer.h>

#include <pcl/common/io.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

using namespace pcl::console;
namespace sq = pcl::superquadric;
namespace sqv = pcl::superquadric::visualization;

namespace
{
const char *const kNoXvfbVariable = "PCL_SQ_RENDER_NO_XVFB";
const char *const kUnderXvfbVariable = "PCL_SQ_RENDER_UNDER_XVFB";
// -noreset: without it Xvfb resets whenever its last client disconnects and drops connections made meanwhile
// (the library retries those, but there is no reason to provoke them).
const char *const kXvfbScreen = "-screen 0 1280x1024x24 -noreset";
const int kMaxXvfbAttempts = 3;

/** The help's text before the options. */
std::string
usage ()
{
  char text[2048];
  std::snprintf (
      text, sizeof (text),
      "Render a cloud and its superquadric parts offscreen to a PNG image.\n\n"
      "Usage: pcl_sq_render cloud.pcd [sq.pcd] out.png [options]\n"
      "  Renders cloud.pcd (points coloured by their label field, else by their rgb field, else by depth)\n"
      "  and the parts of sq.pcd (superquadrics as translucent surfaces, planes as translucent\n"
      "  rectangles, in the colour of their label: a part and its points match) offscreen to out.png.\n"
      "  View: from cloud.pcd's sensor origin (VIEWPOINT) towards the cloud, like the range image seen from\n"
      "  the sensor (identity orientation: looking along +z, x to the right, y down), moved back so that\n"
      "  the whole scene fits; label 0 is grey.\n"
      "  Display: rendering needs an X display with GLX. When DISPLAY is unset or cannot be opened,\n"
      "  pcl_sq_render re-runs itself under `xvfb-run -a -s \"%s\"` (install it with\n"
      "  `apt-get install xvfb xauth`); set %s=1 to fail instead.\n",
      kXvfbScreen, kNoXvfbVariable);
  return text;
}

bool
fileReadable (const std::string &path, std::string &error)
{
  struct stat st {};
  if (::stat (path.c_str (), &st) != 0)
  {
    error = "cannot open '" + path + "': " + std::strerror (errno);
    return false;
  }
  if (!S_ISREG (st.st_mode))
  {
    error = "'" + path + "' is not a regular file";
    return false;
  }
  if (::access (path.c_str (), R_OK) != 0)
  {
    error = "cannot read '" + path + "': " + std::strerror (errno);
    return false;
  }
  return true;
}

std::string
directoryOf (const std::string &path)
{
  const std::string::size_type slash = path.rfind ('/');
  if (slash == std::string::npos)
    return ".";
  if (slash == 0)
    return "/";
  return path.substr (0, slash);
}

/** Full path of an executable found on PATH, empty when there is none. */
std::string
findOnPath (const std::string &program)
{
  const char *path = std::getenv ("PATH");
  if (path == nullptr)
    return {};
  std::string entries (path);
  std::string::size_type start = 0;
  while (start <= entries.size ())
  {
    std::string::size_type end = entries.find (':', start);
    if (end == std::string::npos)
      end = entries.size ();
    std::string dir = entries.substr (start, end - start);
    if (dir.empty ())
      dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (::stat (candidate.c_str (), &st) == 0 && S_ISREG (st.st_mode) && ::access (candidate.c_str (), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  return {};
}

std::string
selfExecutable (const char *argv0)
{
  std::vector<char> buffer (4096);
  const ssize_t n = ::readlink ("/proc/self/exe", buffer.data (), buffer.size () - 1);
  if (n > 0)
    return std::string (buffer.data (), static_cast<std::size_t> (n));
  return argv0;
}

/** PCL 1.13's PCDReader::read () crashes on files whose header has no FIELDS (e.g. empty or text files): check
  * the header first. */
bool
looksLikePCD (const std::string &path, std::string &error)
{
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader (path, header, origin, orientation, version, data_type, data_index) != 0 ||
      header.fields.empty ())
  {
    error = "cannot read '" + path + "' as a PCD file (malformed or missing header)";
    return false;
  }
  return true;
}

std::string
commandLine (int argc, char **argv)
{
  std::string line = "pcl_sq_render";
  for (int i = 1; i < argc; ++i)
    line += std::string (" ") + argv[i];
  return line;
}

/** Make sure rendering will find a display: returns true to go on rendering here. Otherwise it re-executes
  * the program under xvfb-run (and does not return), or prints what to do and returns false.
  *
  * The re-executed program gets PCL_SQ_RENDER_UNDER_XVFB = attempt number, so it never loops: when the virtual
  * display is unusable (e.g. another xvfb-run raced for the same server number) it retries under a new
  * xvfb-run at most kMaxXvfbAttempts times, then fails. The server number search starts at a number derived
  * from the process id rather than at xvfb-run's fixed 99, which makes such races unlikely.
  */
bool
ensureDisplay (int argc, char **argv)
{
  std::string why;
  if (sqv::displayAvailable (why))
    return true;
  const char *under_xvfb = std::getenv (kUnderXvfbVariable);
  const int attempt = under_xvfb ? std::max (1, std::atoi (under_xvfb)) : 0;
  if (attempt >= kMaxXvfbAttempts)
  {
    print_error ("No usable X display even under xvfb-run (%d attempts): %s.\n", attempt, why.c_str ());
    print_error ("Check that Xvfb works, e.g. `xvfb-run -a glxinfo` (package mesa-utils).\n");
    return false;
  }
  if (attempt == 0 && std::getenv (kNoXvfbVariable) != nullptr)
  {
    print_error ("No usable X display: %s; not starting xvfb-run because %s is set.\n", why.c_str (),
                 kNoXvfbVariable);
    print_error ("Set DISPLAY to a working X server, or run under a virtual one: `xvfb-run -a %s`.\n",
                 commandLine (argc, argv).c_str ());
    return false;
  }
  const std::string xvfb_run = findOnPath ("xvfb-run");
  const std::string xauth = findOnPath ("xauth");
  if (xvfb_run.empty () || xauth.empty ())
  {
    print_error ("No usable X display (%s), and %s is not installed, so no virtual display can be started.\n",
                 why.c_str (), xvfb_run.empty () ? "xvfb-run" : "xauth (needed by xvfb-run)");
    print_error ("Install it with `apt-get install xvfb xauth` (Debian/Ubuntu), then run `xvfb-run -a %s`,\n",
                 commandLine (argc, argv).c_str ());
    print_error ("or set DISPLAY to a working X server.\n");
    return false;
  }
  if (attempt == 0)
    print_warn ("No usable X display (%s): re-running under %s.\n", why.c_str (), xvfb_run.c_str ());
  else
    print_warn ("The virtual display is unusable (%s): retrying under a new %s (attempt %d of %d).\n",
                why.c_str (), xvfb_run.c_str (), attempt + 1, kMaxXvfbAttempts);
  const unsigned server_start =
      100u + (static_cast<unsigned> (::getpid ()) * 7919u + static_cast<unsigned> (attempt) * 1237u) % 9000u;
  const std::string self = selfExecutable (argv[0]);
  std::vector<std::string> args = {xvfb_run, "-n", std::to_string (server_start), "-a", "-s", kXvfbScreen, self};
  for (int i = 1; i < argc; ++i)
    args.emplace_back (argv[i]);
  std::vector<char *> exec_argv;
  for (std::string &a : args)
    exec_argv.push_back (a.data ());
  exec_argv.push_back (nullptr);
  ::setenv (kUnderXvfbVariable, std::to_string (attempt + 1).c_str (), 1);
  std::fflush (nullptr);
  ::execv (xvfb_run.c_str (), exec_argv.data ());
  print_error ("Could not run %s: %s.\n", xvfb_run.c_str (), std::strerror (errno));
  return false;
}

int
run (int argc, char **argv)
{
  sqv::RenderOptions options;
  std::string focus = "all", frame_path;
  pcl_sq_tools::OptionTable table ("pcl_sq_render", usage ());
  table.section ("Options:");
  table.add ("-width", "W", options.width, "image width in pixels, in [16, 16384]", 16, 16384);
  table.add ("-height", "H", options.height, "image height in pixels, in [16, 16384]", 16, 16384);
  table.add ("-point_size", "S", options.point_size, "size of the cloud points in pixels, in (0, 64]",
             pcl_sq_tools::OptionTable::Above {0.0}, 64.0);
  table.add ("-opacity", "O", options.surface_opacity, "opacity of the part surfaces, in [0, 1]", 0.0, 1.0);
  table.custom ("-focus", "F", "what the view frames: all (cloud and parts) or parts (of sq.pcd, e.g. not the table)",
                focus, [&focus] (const std::string &text, std::string &why) {
                  if (text != "all" && text != "parts")
                  {
                    why = "must be 'all' or 'parts'";
                    return false;
                  }
                  focus = text;
                  return true;
                });
  table.add ("-frame", "F.pcd", frame_path, "frame the view on these parts instead (one camera for several "
                                            "images); not with -focus parts")
      .showDefault ("-frame", "none");
  if (find_switch (argc, argv, "-help")) // as PCL's tools
  {
    table.printHelp ();
    return 0;
  }
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  if (std::getenv (kUnderXvfbVariable) == nullptr) // re-run under xvfb-run: the banner was printed once
    print_info ("Render a cloud and its superquadric parts to a PNG image. For more information, use: %s -h\n",
                argv[0]);
  std::vector<std::string> positional;
  if (!table.parse (argc, argv, positional))
    return 1;
  // The positional arguments: .pcd inputs and the .png output, nothing else.
  std::vector<std::string> pcds, pngs;
  for (const std::string &arg : positional)
  {
    if (pcl_sq_tools::hasExtension (arg, ".pcd"))
      pcds.push_back (arg);
    else if (pcl_sq_tools::hasExtension (arg, ".png"))
      pngs.push_back (arg);
    else
    {
      print_error ("Unexpected argument '%s': expected cloud.pcd [sq.pcd] out.png (.pcd inputs, .png output).\n",
                   arg.c_str ());
      return 1;
    }
  }
  if (pcds.empty () || pcds.size () > 2)
  {
    print_error ("Need one or two .pcd inputs (cloud.pcd [sq.pcd]), got %zu.\n", pcds.size ());
    return 1;
  }
  if (pngs.size () != 1)
  {
    print_error ("Need exactly one .png output file, got %zu.\n", pngs.size ());
    return 1;
  }
  const std::string cloud_path = pcds[0];
  const std::string sq_path = pcds.size () > 1 ? pcds[1] : "";
  const std::string out_path = pngs[0];
  std::string error;

  // Cheap checks of the file names before any loading.
  for (const std::string &in : {cloud_path, sq_path, frame_path})
  {
    if (in.empty ())
      continue;
    if (!fileReadable (in, error))
    {
      print_error ("%s.\n", error.c_str ());
      return 1;
    }
    if (in == out_path || sq::isSameFile (in, out_path))
    {
      print_error ("The output file '%s' is also an input file; refusing to overwrite it.\n", out_path.c_str ());
      return 1;
    }
  }
  if (!sq_path.empty () && (sq_path == cloud_path || sq::isSameFile (sq_path, cloud_path)))
    print_warn ("The cloud and the superquadric file are the same file '%s'.\n", sq_path.c_str ());
  const std::string out_dir = directoryOf (out_path);
  if (::access (out_dir.c_str (), W_OK) != 0)
  {
    print_error ("Cannot write to the output directory '%s': %s.\n", out_dir.c_str (), std::strerror (errno));
    return 1;
  }

  // Load.
  TicToc tt;
  tt.tic ();
  print_highlight ("Loading ");
  print_value ("%s ", cloud_path.c_str ());
  // The tools' common loader: PCD validation before PCL's reader (which can crash on garbage), float x y z, at
  // least one finite point, no absurd coordinates.
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (cloud_path, loaded))
  {
    print_error ("Cannot read '%s' as a PCD file to render (see above).\n", cloud_path.c_str ());
    return 1;
  }
  const pcl::PCLPointCloud2 &cloud = loaded.blob;
  const Eigen::Vector4f &origin = loaded.origin;
  const Eigen::Quaternionf &orientation = loaded.orientation;
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms : ");
  print_value ("%u", cloud.width * cloud.height);
  print_info (" points]\n");
  print_info ("Available dimensions: ");
  print_value ("%s\n", pcl::getFieldsList (cloud).c_str ());
  if (origin.head<3> ().allFinite ())
    options.sensor_origin = origin.head<3> ().cast<double> ();
  if (orientation.coeffs ().allFinite () && orientation.norm () > 0.0f)
    options.sensor_orientation = orientation.normalized ().toRotationMatrix ().cast<double> ();

  sqv::SceneRenderer renderer (options);
  if (!renderer.addCloud (cloud, &error))
  {
    print_error ("Cannot render '%s': %s.\n", cloud_path.c_str (), error.c_str ());
    return 1;
  }
  if (renderer.getPointCount () == 0)
    print_warn ("'%s' has no finite points.\n", cloud_path.c_str ());

  if (!sq_path.empty ())
  {
    tt.tic ();
    print_highlight ("Loading ");
    print_value ("%s ", sq_path.c_str ());
    std::vector<sq::SuperquadricPart> parts;
    if (!looksLikePCD (sq_path, error) || !sq::loadSuperquadricPCD (sq_path, parts, error))
    {
      print_info ("\n");
      print_error ("'%s' is not a valid superquadric PCD file: %s.\n", sq_path.c_str (), error.c_str ());
      return 1;
    }
    print_info ("[done, ");
    print_value ("%g", tt.toc ());
    print_info (" ms : ");
    print_value ("%zu", parts.size ());
    print_info (" parts]\n");
    renderer.addParts (parts);
    if (renderer.getPartCount () != parts.size ())
      print_warn ("Skipped %zu part(s) that cannot be drawn.\n", parts.size () - renderer.getPartCount ());
  }
  if (renderer.getPointCount () == 0 && renderer.getPartCount () == 0)
    print_warn ("Nothing to draw: the image will show only the background.\n");
  if (focus == "parts" && !frame_path.empty ())
  {
    print_error ("-frame and -focus parts both say what the view frames: give one.\n");
    return 1;
  }
  if (focus == "parts" && (sq_path.empty () || renderer.getPartCount () == 0))
  {
    print_error ("-focus parts needs an sq.pcd with drawable parts.\n");
    return 1;
  }
  if (focus == "parts" || !frame_path.empty ())
  {
    // Frame these parts alone (same viewing direction), then draw everything with that camera.
    const std::string &framed = frame_path.empty () ? sq_path : frame_path;
    std::vector<sq::SuperquadricPart> parts;
    if (!looksLikePCD (framed, error) || !sq::loadSuperquadricPCD (framed, parts, error))
    {
      print_error ("'%s' is not a valid superquadric PCD file: %s.\n", framed.c_str (), error.c_str ());
      return 1;
    }
    sqv::SceneRenderer framing (options);
    framing.addParts (parts);
    if (framing.getPartCount () == 0)
    {
      print_error ("-frame '%s' has no drawable parts to frame.\n", framed.c_str ());
      return 1;
    }
    options.camera = framing.getCamera ();
    renderer.setOptions (options);
  }

  // Display: render here, or re-run under xvfb-run (does not return), or explain and fail.
  if (!ensureDisplay (argc, argv))
    return 1;

  tt.tic ();
  print_highlight ("Rendering ");
  print_value ("%dx%d ", options.width, options.height);
  sqv::Image image;
  if (!renderer.renderToImage (image, error))
  {
    print_info ("\n");
    print_error ("%s.\n", error.c_str ());
    return 1;
  }
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms : ");
  print_value ("%zu", renderer.getPointCount ());
  print_info (" points, ");
  print_value ("%zu", renderer.getPartCount ());
  print_info (" parts]\n");

  tt.tic ();
  print_highlight ("Writing ");
  print_value ("%s ", out_path.c_str ());
  if (!sqv::SceneRenderer::writePNG (out_path, image, error))
  {
    print_info ("\n");
    print_error ("%s.\n", error.c_str ());
    return 1;
  }
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms : ");
  print_value ("%dx%d", image.width, image.height);
  print_info (" pixels]\n");
  return 0;
}
} // namespace

int
main (int argc, char **argv)
{
  try
  {
    return run (argc, argv);
  }
  catch (const std::exception &e)
  {
    print_error ("Error: %s\n", e.what ());
  }
  catch (...)
  {
    print_error ("Unknown error.\n");
  }
  return 1;
}

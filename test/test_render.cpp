/*
 * Tests of the visualization library: offscreen rendering of a labelled cloud and its superquadrics to PNG.
 * Rendering tests are skipped (GTEST_SKIP) when no X display with GLX is available; ctest runs them under
 * xvfb-run when it is installed.
 */
#include <pcl/superquadric/superquadric_io.h>
#include <pcl/superquadric/surface_sampling.h>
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
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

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

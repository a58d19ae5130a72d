/*
 * Tests of the range-scanner simulator: ray casting, deformations, scene files, rendering.
 */
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/simulation/part_deformation.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/ray_casting.h>
#include <pcl/superquadric/simulation/scene_description.h>

#include <gtest/gtest.h>

#include "scene_rendering.h"
#include "test_paths.h"

using pcl::superquadric::test::sourceDir;
#include <nlohmann/json.hpp>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
/** A directory of this process's own, removed with everything in it when the process ends. */
struct ScratchDirectory
{
  std::string path;

  ScratchDirectory ()
  {
    char tmpl[] = "/tmp/test_range_scanner_XXXXXX";
    const char *d = ::mkdtemp (tmpl);
    path = d ? d : "";
  }

  ~ScratchDirectory ()
  {
    if (!path.empty ())
    {
      std::error_code ignored;
      std::filesystem::remove_all (path, ignored);
    }
  }
};

std::string
tempDir ()
{
  static const ScratchDirectory dir;
  return dir.path.empty () ? std::string ("/tmp") : dir.path;
}

void
writeText (const std::string &path, const std::string &text)
{
  std::ofstream out (path, std::ios::binary);
  out << text;
}

/** A scene JSON with a small sensor (fast) and the given extra members. */
std::string
sceneJson (const std::string &members, int pixels = 120)
{
  return R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm",
             "sensor": {"width": )" + std::to_string (pixels) + R"(, "height": )" + std::to_string (pixels) +
         R"(, "position": [0, -300, 550], "look_at": [0, 0, 20], "up": [0, 0, 1], "fov_deg": 15})" +
         (members.empty () ? "" : ", " + members) + "}";
}

bool
parse (const std::string &text, sq::SceneDescription &scene, std::string &error)
{
  return sq::parseSceneDescription (text, tempDir (), scene, error);
}

sq::ScanResult
render (const std::string &text, int threads = 0)
{
  return sq::test::renderSceneText (text, tempDir (), threads);
}

/** Bitwise equality of x, y, z and label of every point (the padding of PointXYZL is not compared). */
bool
sameBits (const pcl::PointCloud<pcl::PointXYZL> &a, const pcl::PointCloud<pcl::PointXYZL> &b)
{
  if (a.size () != b.size () || a.width != b.width || a.height != b.height)
    return false;
  for (std::size_t i = 0; i < a.size (); ++i)
    if (std::memcmp (&a[i].x, &b[i].x, 3 * sizeof (float)) != 0 || a[i].label != b[i].label)
      return false;
  return true;
}

std::size_t
countFinite (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  std::size_t n = 0;
  for (const auto &p : cloud.points)
    n += std::isfinite (p.x) ? 1 : 0;
  return n;
}

/** A two-part model (body + flexible head) written as JSON through toJson(). */
std::string
writeTwoPartModel (const std::string &name)
{
  sq::ObjectModel model;
  model.name = "snowman";
  model.units = "mm";
  sq::ModelPart body;
  body.name = "body";
  body.size = Vector3d (20, 20, 25);
  body.e1 = 0.5;
  body.e2 = 1.0;
  sq::ModelPart head;
  head.name = "head";
  head.size = Vector3d (10, 10, 12);
  head.e1 = 1.0;
  head.e2 = 1.0;
  model.parts = {body, head};
  sq::Joint joint;
  joint.parent = "body";
  joint.child = "head";
  joint.parent_offset = Vector3d (0, 0, 25);
  joint.child_offset = Vector3d (0, 0, -12);
  joint.type = sq::JointType::FLEXIBLE;
  model.joints = {joint};
  model.central_part = "body";
  model.search_order = {"body", "head"};
  const std::string path = tempDir () + "/" + name;
  writeText (path, sq::toJson (model));
  return path;
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// Ray casting

TEST (RayCasting, SphereAnalytic)
{
  const Vector3d c (3, -2, 5);
  const sq::Superquadric sphere (Vector3d (10, 10, 10), 1.0, 1.0, c);
  std::mt19937 rng (7);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (int i = 0; i < 200; ++i)
  {
    const Vector3d o = c + Vector3d (u (rng), u (rng), u (rng)).normalized () * 50.0;
    const Vector3d target = c + Vector3d (u (rng), u (rng), u (rng)) * 6.0;
    const Vector3d d = (target - o).normalized ();
    // |o + t d - c|^2 = r^2
    const Vector3d oc = o - c;
    const double b = oc.dot (d), disc = b * b - (oc.squaredNorm () - 100.0);
    ASSERT_GT (disc, 0.0);
    const double t_exact = -b - std::sqrt (disc);
    double t;
    ASSERT_TRUE (sq::intersectRaySuperquadric (sphere, o, d, 0.0, 1e3, t));
    EXPECT_NEAR (t, t_exact, 1e-7);
  }
}

TEST (RayCasting, BoxLikeMatchesBox)
{
  const Eigen::Matrix3d R = sq::rotationFromEulerZYZ (0.3, 0.7, -0.4);
  const Vector3d c (10, 20, 30), a (15, 10, 20);
  const sq::Superquadric boxlike (a, 0.1, 0.1, c, R);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.linear () = R;
  pose.translation () = c;
  std::mt19937 rng (3);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 300; ++i)
  {
    const Vector3d o = c + Vector3d (u (rng), u (rng), u (rng)).normalized () * 100.0;
    // Aim at the inner part of the box so the face, not a rounded edge, is hit.
    const Vector3d target = c + R * Vector3d (u (rng) * 0.6 * a[0], u (rng) * 0.6 * a[1], u (rng) * 0.6 * a[2]);
    const Vector3d d = (target - o).normalized ();
    double t_box, t_sq;
    ASSERT_TRUE (sq::intersectRayBox (pose, a, o, d, 0.0, 1e3, t_box));
    ASSERT_TRUE (sq::intersectRaySuperquadric (boxlike, o, d, 0.0, 1e3, t_sq));
    // The e = 0.1 surface lies inside the box and within a few percent of it away from the edges.
    const Vector3d p_box = R.transpose () * (o + t_box * d - c);
    if ((p_box.cwiseAbs ().array () / a.array ()).maxCoeff () > 0.9999 &&
        ((p_box.cwiseAbs ().array () / a.array ()) < 0.75).count () == 2)
    {
      EXPECT_GE (t_sq, t_box - 1e-9);
      EXPECT_NEAR (t_sq, t_box, 0.02 * a.minCoeff ());
      ++compared;
    }
  }
  EXPECT_GT (compared, 50);
}

TEST (RayCasting, CylinderLike)
{
  // e1 = 0.1, e2 = 1: a cylinder of radius 8 and half height 20. In the plane z = 0 the surface is exactly the
  // circle x^2 + y^2 = r^2.
  const sq::Superquadric cyl (Vector3d (8, 8, 20), 0.1, 1.0);
  for (int i = 0; i < 50; ++i)
  {
    const double y0 = -7.9 + i * 0.3;
    const Vector3d o (-50, y0, 0), d (1, 0, 0);
    double t;
    ASSERT_TRUE (sq::intersectRaySuperquadric (cyl, o, d, 0.0, 1e3, t)) << y0;
    EXPECT_NEAR (t, 50.0 - std::sqrt (64.0 - y0 * y0), 1e-6) << y0;
  }
  // From above, near the axis: the flat cap at z ~ 20.
  double t;
  ASSERT_TRUE (sq::intersectRaySuperquadric (cyl, Vector3d (1, 2, 100), Vector3d (0, 0, -1), 0.0, 1e3, t));
  EXPECT_NEAR (100.0 - t, 20.0, 0.2);
}

TEST (RayCasting, HitsSatisfyFOne)
{
  std::mt19937 rng (11);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (double e1 : {0.1, 0.5, 1.0, 1.9})
    for (double e2 : {0.1, 0.5, 1.0, 1.9})
    {
      const sq::Superquadric s (Vector3d (12, 7, 18), e1, e2, Vector3d (5, 6, 7),
                                sq::rotationFromEulerZYZ (u (rng) * 3, u (rng) * 1.5 + 1.5, u (rng) * 3));
      int hits = 0;
      for (int i = 0; i < 100; ++i)
      {
        const Vector3d o = s.getTranslation () + Vector3d (u (rng), u (rng), u (rng)).normalized () * 80.0;
        const Vector3d target = s.toWorld (Vector3d (u (rng) * 12, u (rng) * 7, u (rng) * 18));
        const Vector3d d = (target - o).normalized ();
        double t;
        if (!sq::intersectRaySuperquadric (s, o, d, 0.0, 1e3, t))
        {
          // A miss must really be a miss: no sample along the ray is inside.
          for (int k = 0; k <= 2000; ++k)
            ASSERT_GT (s.logInsideOutside (o + (k * 0.08) * d), 0.0) << e1 << " " << e2;
          continue;
        }
        ++hits;
        EXPECT_NEAR (s.insideOutside (o + t * d), 1.0, 1e-5) << "e1 " << e1 << " e2 " << e2;
        // ... and it is the first: nothing before it is inside.
        for (int k = 1; k < 200; ++k)
          ASSERT_GT (s.logInsideOutside (o + (t * k / 200.0) * d), 0.0) << e1 << " " << e2;
      }
      EXPECT_GT (hits, 20) << e1 << " " << e2;
    }
}

TEST (RayCasting, GrazingRays)
{
  const double r = 10.0;
  const sq::Superquadric sphere (Vector3d (r, r, r), 1.0, 1.0);
  for (double rel : {1e-2, 1e-4, 1e-6})
  {
    double t;
    EXPECT_TRUE (sq::intersectRaySuperquadric (sphere, Vector3d (-100, r * (1 - rel), 0), Vector3d (1, 0, 0), 0.0,
                                               1e3, t))
        << rel;
    EXPECT_NEAR (sphere.insideOutside (Vector3d (-100 + t, r * (1 - rel), 0)), 1.0, 1e-6);
    EXPECT_FALSE (sq::intersectRaySuperquadric (sphere, Vector3d (-100, r * (1 + rel), 0), Vector3d (1, 0, 0),
                                                0.0, 1e3, t))
        << rel;
  }
  // Grazing along the flat face of a near-box (e = 0.1), just inside and just outside its top face.
  const sq::Superquadric boxlike (Vector3d (10, 10, 10), 0.1, 0.1);
  double t;
  EXPECT_TRUE (sq::intersectRaySuperquadric (boxlike, Vector3d (-100, 0, 9.9), Vector3d (1, 0, 0), 0.0, 1e3, t));
  EXPECT_NEAR (boxlike.insideOutside (Vector3d (-100 + t, 0, 9.9)), 1.0, 1e-5);
  EXPECT_FALSE (sq::intersectRaySuperquadric (boxlike, Vector3d (-100, 0, 10.01), Vector3d (1, 0, 0), 0.0, 1e3, t));
  // A slanted ray that touches a near-box corner region only briefly.
  const Vector3d o (-100, -100, 0), d = Vector3d (1, 1, 0).normalized ();
  EXPECT_TRUE (sq::intersectRaySuperquadric (boxlike, o, d, 0.0, 1e3, t));
  EXPECT_NEAR (boxlike.insideOutside (o + t * d), 1.0, 1e-5);
}

TEST (RayCasting, NothingBehindTheOrigin)
{
  const sq::Superquadric sphere (Vector3d (10, 10, 10), 1.0, 1.0);
  double t;
  EXPECT_FALSE (sq::intersectRaySuperquadric (sphere, Vector3d (0, 0, 50), Vector3d (0, 0, 1), 0.0, 1e3, t));
  EXPECT_FALSE (sq::intersectRaySuperquadric (sphere, Vector3d (0, 0, 50), Vector3d (0, 0, -1), 0.0, 30.0, t));
  ASSERT_TRUE (sq::intersectRaySuperquadric (sphere, Vector3d (0, 0, 50), Vector3d (0, 0, -1), 0.0, 1e3, t));
  EXPECT_NEAR (t, 40.0, 1e-8);
  // Starting inside: hit at t_min.
  ASSERT_TRUE (sq::intersectRaySuperquadric (sphere, Vector3d (0, 0, 0), Vector3d (0, 0, 1), 0.5, 1e3, t));
  EXPECT_EQ (t, 0.5);
}

TEST (RayCasting, PlaneAndBox)
{
  double t;
  ASSERT_TRUE (sq::intersectRayPlane (Vector3d (0, 0, 5), Vector3d (0, 0, 2), Vector3d (1, 1, 20),
                                      Vector3d (0, 0.6, -0.8), 0.0, 1e3, t));
  EXPECT_NEAR (t, 15.0 / 0.8, 1e-12);
  EXPECT_FALSE (sq::intersectRayPlane (Vector3d (0, 0, 5), Vector3d (0, 0, 1), Vector3d (1, 1, 20),
                                       Vector3d (0, 0, 1), 0.0, 1e3, t));
  EXPECT_FALSE (sq::intersectRayPlane (Vector3d (0, 0, 5), Vector3d (0, 0, 1), Vector3d (1, 1, 20),
                                       Vector3d (1, 0, 0), 0.0, 1e3, t));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.linear () = Eigen::AngleAxisd (M_PI / 4, Vector3d::UnitZ ()).toRotationMatrix ();
  pose.translation () = Vector3d (10, 0, 0);
  Vector3d n;
  ASSERT_TRUE (sq::intersectRayBox (pose, Vector3d (1, 1, 1), Vector3d (-10, 0, 0), Vector3d (1, 0, 0), 0.0, 1e3, t,
                                    &n));
  EXPECT_NEAR (t, 20.0 - std::sqrt (2.0), 1e-12);
  EXPECT_NEAR (n.dot (Vector3d (-1, 0, 0)), std::sqrt (0.5), 1e-12);
  EXPECT_FALSE (sq::intersectRayBox (pose, Vector3d (1, 1, 1), Vector3d (-10, 0, 0), Vector3d (-1, 0, 0), 0.0, 1e3,
                                     t));
  EXPECT_FALSE (sq::intersectRayBox (pose, Vector3d (1, 1, 1), Vector3d (-10, 3, 0), Vector3d (1, 0, 0), 0.0, 1e3, t));
}

// ---------------------------------------------------------------------------------------------------------------
// Deformations

TEST (PartDeformation, IdealIsTheExactSuperquadric)
{
  const sq::Superquadric s (Vector3d (12, 7, 18), 0.3, 0.8, Vector3d (1, 2, 3), sq::rotationFromEulerZYZ (0.2, 0.4, 0.6));
  const sq::DeformedSuperquadric ideal = sq::makeDeformedPart (s, sq::DeformationLevels::ideal (), 42);
  EXPECT_TRUE (ideal.isIdeal ());
  EXPECT_EQ (ideal.superquadric ().toParameters (), s.toParameters ());
  std::mt19937 rng (5);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (int i = 0; i < 100; ++i)
  {
    const Vector3d p = s.getTranslation () + Vector3d (u (rng), u (rng), u (rng)) * 30.0;
    EXPECT_NEAR (ideal.logInsideOutside (p), s.logInsideOutside (p), 1e-12);
    const Vector3d o = s.getTranslation () + Vector3d (u (rng), u (rng), u (rng)).normalized () * 80.0;
    const Vector3d d = (s.getTranslation () + Vector3d (u (rng), u (rng), u (rng)) * 8.0 - o).normalized ();
    double t1, t2;
    const bool h1 = ideal.intersectRay (o, d, 0.0, 1e3, t1);
    const bool h2 = sq::intersectRaySuperquadric (s, o, d, 0.0, 1e3, t2);
    ASSERT_EQ (h1, h2);
    if (h1)
      EXPECT_NEAR (t1, t2, 1e-6);
  }
}

TEST (PartDeformation, InverseAndSurface)
{
  const sq::Superquadric s (Vector3d (8, 6, 20), 0.5, 1.0);
  sq::PartDeformation def;
  def.taper_x = 0.3;
  def.taper_y = -0.2;
  def.bend_curvature = 0.01;
  const sq::DeformedSuperquadric d (s, def);
  for (double eta = -1.4; eta <= 1.4; eta += 0.2)
    for (double omega = -3.0; omega <= 3.0; omega += 0.5)
    {
      const Vector3d p = s.surfacePoint (eta, omega);
      const Vector3d q = d.deformLocal (p);
      EXPECT_LT ((d.undeformLocal (q) - p).norm (), 1e-9);
      EXPECT_NEAR (d.logInsideOutsideLocal (q), 0.0, 1e-8);
      EXPECT_TRUE (d.localBounds ().contains (q));
    }
  // With bumps the forward-mapped surface is still the zero set.
  const sq::DeformedSuperquadric bumpy = sq::makeDeformedPart (s, sq::DeformationLevels::realistic (), 9);
  ASSERT_FALSE (bumpy.isIdeal ());
  const sq::Superquadric &base = bumpy.superquadric ();
  for (double eta = -1.4; eta <= 1.4; eta += 0.2)
    for (double omega = -3.0; omega <= 3.0; omega += 0.5)
    {
      const Vector3d p = base.toLocal (base.surfacePoint (eta, omega));
      const Vector3d q = bumpy.deformLocal (p);
      EXPECT_NEAR (bumpy.logInsideOutsideLocal (q), 0.0, 1e-6);
      EXPECT_TRUE (bumpy.localBounds ().contains (q));
    }
}

TEST (PartDeformation, TaperAndBendChangeHits)
{
  const sq::Superquadric s (Vector3d (8, 8, 20), 0.5, 1.0);
  sq::PartDeformation taper;
  taper.taper_x = 0.5;
  sq::PartDeformation bend;
  bend.bend_curvature = 0.02;
  const sq::DeformedSuperquadric ideal (s), tapered (s, taper), bent (s, bend);
  // Horizontal rays along -x at the height z = 15: tapering with K_x > 0 widens the top.
  const Vector3d o (100, 0, 15), d (-1, 0, 0);
  double t_ideal, t_taper, t_bend;
  ASSERT_TRUE (ideal.intersectRay (o, d, 0.0, 1e3, t_ideal));
  ASSERT_TRUE (tapered.intersectRay (o, d, 0.0, 1e3, t_taper));
  ASSERT_TRUE (bent.intersectRay (o, d, 0.0, 1e3, t_bend));
  EXPECT_LT (t_taper, t_ideal - 1.0);
  EXPECT_NE (t_bend, t_ideal);
  // The hit points lie on the deformed surfaces.
  EXPECT_NEAR (tapered.logInsideOutsideLocal (o + t_taper * d), 0.0, 1e-6);
  EXPECT_NEAR (bent.logInsideOutsideLocal (o + t_bend * d), 0.0, 1e-6);
  // Bending towards +x moves the top of the part to +x: the ray from +x hits it earlier.
  EXPECT_LT (t_bend, t_ideal);
  // Tapered: the analytic hit, x = (K z / a3 + 1) * x_ideal.
  const double x_ideal = 100.0 - t_ideal;
  EXPECT_NEAR (100.0 - t_taper, (0.5 * 15.0 / 20.0 + 1.0) * x_ideal, 1e-6);
}

TEST (PartDeformation, Reproducible)
{
  const sq::Superquadric s (Vector3d (8, 6, 20), 0.5, 1.0);
  const auto a = sq::makeDeformedPart (s, sq::DeformationLevels::realistic (), 77);
  const auto b = sq::makeDeformedPart (s, sq::DeformationLevels::realistic (), 77);
  const auto c = sq::makeDeformedPart (s, sq::DeformationLevels::realistic (), 78);
  EXPECT_EQ (a.superquadric ().toParameters (), b.superquadric ().toParameters ());
  EXPECT_EQ (a.deformation ().taper_x, b.deformation ().taper_x);
  EXPECT_NE (a.deformation ().taper_x, c.deformation ().taper_x);
  const Vector3d sa = a.superquadric ().getSize ();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR (sa[i] / s.getSize ()[i], 1.0, 0.1 + 1e-12);
  EXPECT_LE (std::abs (a.deformation ().taper_x), 0.2);
}

// ---------------------------------------------------------------------------------------------------------------
// Scene files

TEST (SceneDescription, DefaultsAndExample)
{
  sq::SceneDescription scene;
  std::string error;
  ASSERT_TRUE (parse (R"({"format": "pcl_superquadric.scene", "version": 1})", scene, error)) << error;
  EXPECT_EQ (scene.sensor.width, 450);
  EXPECT_EQ (scene.sensor.height, 450);
  EXPECT_NEAR ((scene.sensor.position - scene.sensor.look_at).norm (), 583.0, 30.0);
  EXPECT_TRUE (scene.realism.isIdeal ());
  EXPECT_EQ (scene.seed, 1u);
  ASSERT_TRUE (sq::loadSceneDescription (sourceDir () + "/data/scenes/table_primitives.json",
                                         scene, error))
      << error;
  EXPECT_EQ (scene.planes.size (), 1u);
  EXPECT_GE (scene.superquadrics.size (), 2u);
  EXPECT_GE (scene.boxes.size (), 1u);
  ASSERT_TRUE (parse (sceneJson (R"("realism": {"level": "realistic", "bumps": 0.05})"), scene, error)) << error;
  EXPECT_EQ (scene.realism.taper, 0.2);
  EXPECT_EQ (scene.realism.bumps, 0.05);
  EXPECT_EQ (scene.realism_name, "custom");
}

TEST (SceneDescription, BadFiles)
{
  sq::SceneDescription scene;
  std::string error;
  EXPECT_FALSE (parse ("{ not json", scene, error));
  EXPECT_NE (error.find ("JSON"), std::string::npos) << error;
  EXPECT_FALSE (parse (sceneJson (R"("colour": 3)"), scene, error));
  EXPECT_NE (error.find ("colour"), std::string::npos) << error;
  EXPECT_NE (error.find ("unknown key"), std::string::npos) << error;
  EXPECT_FALSE (parse (sceneJson (R"("superquadrics": [{"a": [1, 2, 3], "e": [1, 1]}, {"a": [1, -2, 3], "e": [1, 1]}])"),
                       scene, error));
  EXPECT_EQ (error.rfind ("superquadrics[1].a[1]:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("boxes": [{"size": [1, 0, 3]}])"), scene, error));
  EXPECT_EQ (error.rfind ("boxes[0].size[1]:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("boxes": [{"size": [1, 1, 3], "colour": 1}])"), scene, error));
  EXPECT_EQ (error.rfind ("boxes[0].colour:", 0), 0u) << error;
  const std::string model = writeTwoPartModel ("good_model.json");
  EXPECT_FALSE (parse (sceneJson (R"("objects": [{"model": "good_model.json"}, {"model": "missing_model.json"}])"),
                       scene, error));
  EXPECT_EQ (error.rfind ("objects[1].model: cannot load 'missing_model.json'", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("objects": [{"model": "good_model.json", "joint_angles_deg": {"hand": [0, 1, 0]}}])"),
                       scene, error));
  EXPECT_EQ (error.rfind ("objects[0].joint_angles_deg.hand:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("sensor": {"width": 0})"), scene, error));
  EXPECT_EQ (error.rfind ("sensor.width:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("noise": {"range_sigma": -1})"), scene, error));
  EXPECT_EQ (error.rfind ("noise.range_sigma:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("realism": {"level": "fancy"})"), scene, error));
  EXPECT_EQ (error.rfind ("realism.level:", 0), 0u) << error;
  EXPECT_FALSE (parse (R"({"format": "something", "version": 1})", scene, error));
  EXPECT_EQ (error.rfind ("format:", 0), 0u) << error;
  EXPECT_FALSE (parse (R"({"format": "pcl_superquadric.scene", "version": 2})", scene, error));
  EXPECT_EQ (error.rfind ("version:", 0), 0u) << error;
  EXPECT_FALSE (parse ("[1, 2]", scene, error));
  EXPECT_FALSE (parse (sceneJson (R"("seed": -3)"), scene, error));
  EXPECT_EQ (error.rfind ("seed:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("planes": [{"normal": [0, 0, 0]}])"), scene, error));
  EXPECT_EQ (error.rfind ("planes[0].normal:", 0), 0u) << error;
  // Missing and unreadable files.
  EXPECT_FALSE (sq::loadSceneDescription (tempDir () + "/no_such_scene.json", scene, error));
  EXPECT_NE (error.find ("no_such_scene.json"), std::string::npos);
  EXPECT_FALSE (sq::loadSceneDescription (tempDir (), scene, error));
}

// ---------------------------------------------------------------------------------------------------------------
// Rendering

TEST (RangeScanner, OneSphereOnTheTable)
{
  const sq::ScanResult r = render (
      sceneJson (R"("superquadrics": [{"a": [20, 20, 20], "e": [1, 1], "t": [0, 0, 20]}],
                   "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}])"));
  const sq::Superquadric sphere (Vector3d (20, 20, 20), 1, 1, Vector3d (0, 0, 20));
  std::size_t on_sphere = 0, on_table = 0;
  for (const auto &p : r.cloud.points)
  {
    if (!std::isfinite (p.x))
      continue;
    const Vector3d q (p.x, p.y, p.z);
    if (p.label == sq::scan_labels::superquadric (0))
    {
      EXPECT_NEAR ((q - Vector3d (0, 0, 20)).norm (), 20.0, 1e-3);
      ++on_sphere;
    }
    else
    {
      EXPECT_EQ (p.label, 0u);
      EXPECT_NEAR (q.z (), 0.0, 1e-3);
      EXPECT_GT (sphere.logInsideOutside (q), 0.0);
      ++on_table;
    }
  }
  EXPECT_GT (on_sphere, 500u);
  EXPECT_GT (on_table, 500u);
  ASSERT_EQ (r.parts.size (), 1u);
  EXPECT_EQ (r.parts[0].label, sq::scan_labels::superquadric (0));
  EXPECT_EQ (r.parts[0].support, on_sphere);
  EXPECT_EQ (r.plane_pixels, on_table);
  EXPECT_EQ (r.parts[0].type, sq::PartModelType::SUPERQUADRIC);
  // Sensor pose in the header.
  EXPECT_NEAR (r.cloud.sensor_origin_.y (), -300.0f, 1e-4);
  const Eigen::Vector3f zc = r.cloud.sensor_orientation_ * Eigen::Vector3f::UnitZ ();
  EXPECT_GT (zc.dot (Eigen::Vector3f (0, 300, -530).normalized ()), 0.999f);
}

TEST (RangeScanner, OrganisedWithNaNs)
{
  const sq::ScanResult r = render (
      sceneJson (R"("superquadrics": [{"a": [20, 20, 20], "e": [1, 1], "t": [0, 0, 20]}],
                    "sensor": {"position": [0, -300, 550], "look_at": [0, 0, 20], "up": [0, 0, 1]})", 0));
  EXPECT_EQ (r.cloud.width, 450u);
  EXPECT_EQ (r.cloud.height, 450u);
  EXPECT_EQ (r.cloud.size (), 450u * 450u);
  EXPECT_FALSE (r.cloud.is_dense);
  EXPECT_TRUE (r.cloud.isOrganized ());
  const std::size_t finite = countFinite (r.cloud);
  EXPECT_GT (finite, 100u);
  EXPECT_LT (finite, r.cloud.size () / 2);
  // The sphere is in the middle of the image.
  EXPECT_TRUE (std::isfinite (r.cloud.at (225, 225).x));
  EXPECT_FALSE (std::isfinite (r.cloud.at (0, 0).x));
}

TEST (RangeScanner, LabelsOfAllKinds)
{
  const std::string model = writeTwoPartModel ("label_model.json");
  const std::string text = sceneJson (
      R"("objects": [{"model": "label_model.json", "pose": {"t": [-40, 0, 25]}},
                     {"model": "label_model.json", "pose": {"t": [40, 40, 25]}, "joint_angles_deg": {"head": [0, 30, 0]}}],
         "superquadrics": [{"a": [10, 10, 10], "e": [0.5, 0.5], "t": [40, -50, 10]}],
         "boxes": [{"size": [10, 15, 8], "t": [-40, -60, 8], "euler_zyz_deg": [20, 0, 0]}],
         "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}])",
      200);
  const sq::ScanResult r = render (text);
  ASSERT_EQ (r.parts.size (), 6u);
  ASSERT_EQ (r.objects.size (), 2u);
  EXPECT_EQ (r.objects[0].model_name, "snowman");
  EXPECT_EQ (r.objects[1].part_labels, (std::vector<std::uint32_t> {101, 102}));
  EXPECT_NEAR (r.objects[1].joint_angles.at ("head")[1], 30.0 * M_PI / 180.0, 1e-12);
  const std::vector<std::uint32_t> expected {1, 2, 101, 102, 100001, 200001};
  std::map<std::uint32_t, std::size_t> count;
  for (const auto &p : r.cloud.points)
    if (std::isfinite (p.x))
      ++count[p.label];
  for (std::size_t i = 0; i < r.parts.size (); ++i)
  {
    EXPECT_EQ (r.parts[i].label, expected[i]);
    EXPECT_GT (r.parts[i].support, 20u) << expected[i];
    EXPECT_EQ (r.parts[i].support, count[expected[i]]);
  }
  // Every labelled point lies on its part's surface (all ideal).
  const sq::ObjectModel *unused = nullptr;
  (void) unused;
  for (const auto &p : r.cloud.points)
  {
    if (!std::isfinite (p.x) || p.label == 0)
      continue;
    const Vector3d q (p.x, p.y, p.z);
    if (p.label == 200001)
    {
      const Eigen::Isometry3d pose = r.parts[5].model.getPose ();
      const Vector3d l = (pose.inverse () * q).cwiseAbs ();
      EXPECT_NEAR ((l.array () / Eigen::Array3d (10, 15, 8)).maxCoeff (), 1.0, 1e-4);
      continue;
    }
    const auto it = std::find_if (r.parts.begin (), r.parts.end (), [&] (const auto &part) { return part.label == p.label; });
    ASSERT_NE (it, r.parts.end ());
    EXPECT_NEAR (it->model.insideOutside (q), 1.0, 1e-3) << p.label;
  }
  // Ground-truth parts of the objects are those of forward kinematics.
  sq::ObjectModel m;
  std::string error;
  ASSERT_TRUE (sq::loadObjectModel (model, m, error)) << error;
  const auto fk = sq::forwardKinematics (m, r.objects[1].pose, r.objects[1].joint_angles);
  ASSERT_EQ (fk.size (), 2u);
  EXPECT_LT ((fk[1].toParameters () - r.parts[3].model.toParameters ()).norm (), 1e-9);
  // The sidecar names the model and the labels.
  sq::SceneDescription scene;
  ASSERT_TRUE (parse (text, scene, error));
  const std::string gt = sq::groundTruthToJson (scene, r);
  EXPECT_NE (gt.find ("\"model_name\": \"snowman\""), std::string::npos);
  EXPECT_NE (gt.find ("\"label\": 101"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse (gt);
  EXPECT_EQ (j["format"], "pcl_superquadric.scan_ground_truth");
  ASSERT_EQ (j["objects"].size (), 2u);
  EXPECT_NEAR (j["objects"][1]["joint_angles_deg"]["head"][1].get<double> (), 30.0, 1e-9);
  EXPECT_EQ (j["objects"][1]["parts"][1]["label"], 102);
  EXPECT_EQ (j["objects"][1]["parts"][1]["name"], "head");
  EXPECT_EQ (j["objects"][1]["parts"][1]["support"].get<std::uint32_t> (), r.parts[3].support);
  ASSERT_EQ (j["boxes"].size (), 1u);
  EXPECT_EQ (j["boxes"][0]["label"], 200001);
  ASSERT_EQ (j["superquadrics"].size (), 1u);
  EXPECT_EQ (j["superquadrics"][0]["label"], 100001);
}

TEST (RangeScanner, ExampleScene)
{
  sq::SceneDescription scene;
  std::string error;
  ASSERT_TRUE (sq::loadSceneDescription (sourceDir () + "/data/scenes/table_primitives.json", scene, error)) << error;
  sq::ScanResult r;
  ASSERT_TRUE (sq::renderScene (scene, r, error)) << error;
  EXPECT_EQ (r.cloud.width, 450u);
  EXPECT_EQ (r.parts.size (), scene.superquadrics.size () + scene.boxes.size ());
  for (const auto &part : r.parts)
    EXPECT_GT (part.support, 100u) << part.label;
  EXPECT_GT (r.plane_pixels, 100000u);
  // The ground truth round-trips through a superquadric PCD file.
  const std::string path = tempDir () + "/example_gt.pcd";
  ASSERT_TRUE (sq::saveSuperquadricPCD (path, r.parts, error)) << error;
  std::vector<sq::SuperquadricPart> loaded;
  ASSERT_TRUE (sq::loadSuperquadricPCD (path, loaded, error)) << error;
  ASSERT_EQ (loaded.size (), r.parts.size ());
  for (std::size_t i = 0; i < loaded.size (); ++i)
  {
    EXPECT_EQ (loaded[i].label, r.parts[i].label);
    EXPECT_EQ (loaded[i].support, r.parts[i].support);
  }
}

TEST (RangeScanner, Errors)
{
  sq::RangeScanner scanner;
  sq::ScanResult r;
  std::string error;
  EXPECT_FALSE (scanner.scan (r, error));
  EXPECT_FALSE (error.empty ());
  // A model in another unit than the scene.
  sq::ObjectModel m;
  ASSERT_TRUE (sq::loadObjectModel (writeTwoPartModel ("units_model.json"), m, error)) << error;
  m.units = "m";
  writeText (tempDir () + "/units_model_m.json", sq::toJson (m));
  sq::SceneDescription scene;
  EXPECT_FALSE (parse (sceneJson (R"("objects": [{"model": "units_model_m.json"}])"), scene, error));
  EXPECT_EQ (error.rfind ("objects[0].model:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("objects": [{"model": "units_model.json", "joint_angles_deg": {"body": [0, 1, 0]}}])"),
                       scene, error));
  EXPECT_EQ (error.rfind ("objects[0].joint_angles_deg.body:", 0), 0u) << error;
  EXPECT_FALSE (parse (sceneJson (R"("sensor": {"look_at": [0, -300, 550]})"), scene, error));
  EXPECT_EQ (error.rfind ("sensor.look_at:", 0), 0u) << error;
}

TEST (RangeScanner, NoiseLevel)
{
  const double sigma = 0.5;
  sq::SceneDescription scene;
  std::string error;
  ASSERT_TRUE (parse (sceneJson (R"("planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}], "noise": {"range_sigma": 0.5})",
                                 200),
                      scene, error));
  sq::RangeScanner scanner;
  ASSERT_TRUE (scanner.setScene (scene, error)) << error;
  sq::ScanResult r;
  ASSERT_TRUE (scanner.scan (r, error)) << error;
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  const Vector3d o = scene.sensor.position;
  for (int v = 0; v < 200; ++v)
    for (int u = 0; u < 200; ++u)
    {
      const auto &p = r.cloud.at (u, v);
      ASSERT_TRUE (std::isfinite (p.x));
      const Vector3d d = scanner.pixelDirection (u, v);
      const double t_true = -o.z () / d.z ();
      const double err = (Vector3d (p.x, p.y, p.z) - o).dot (d) - t_true;
      sum += err;
      sum2 += err * err;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt (sum2 / n - mean * mean);
  EXPECT_NEAR (mean, 0.0, 0.02);
  EXPECT_NEAR (sd, sigma, 0.03 * sigma);
}

TEST (RangeScanner, ShadowsRemovePoints)
{
  const std::string base = R"("superquadrics": [{"a": [20, 20, 40], "e": [0.5, 1], "t": [0, 0, 40]}],
                               "boxes": [{"size": [15, 15, 15], "t": [50, 30, 15]}],
                               "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}])";
  const sq::ScanResult plain = render (sceneJson (base, 200));
  const sq::ScanResult shadowed = render (sceneJson (base + R"(, "shadows": {"projector_offset": [150, 0, 0]})", 200));
  const sq::ScanResult zero = render (sceneJson (base + R"(, "shadows": {"projector_offset": [0, 0, 0]})", 200));
  EXPECT_EQ (plain.shadowed_pixels, 0u);
  EXPECT_GT (shadowed.shadowed_pixels, 200u);
  EXPECT_EQ (countFinite (plain.cloud), countFinite (shadowed.cloud) + shadowed.shadowed_pixels);
  // A projector at the camera casts no visible shadows (up to grazing pixels).
  EXPECT_LT (zero.shadowed_pixels, 20u);
  // Shadowed pixels were finite without shadows, and the rest is unchanged.
  for (std::size_t i = 0; i < plain.cloud.size (); ++i)
    if (std::isfinite (shadowed.cloud[i].x))
    {
      ASSERT_EQ (shadowed.cloud[i].x, plain.cloud[i].x);
      ASSERT_EQ (shadowed.cloud[i].label, plain.cloud[i].label);
    }
}

TEST (RangeScanner, DeterministicForAnyThreadCount)
{
  const std::string model = writeTwoPartModel ("det_model.json");
  const std::string text = sceneJson (
      R"("objects": [{"model": "det_model.json", "pose": {"t": [-30, 0, 25]}}],
         "superquadrics": [{"a": [10, 10, 20], "e": [0.3, 1], "t": [40, -30, 20]}],
         "boxes": [{"size": [10, 15, 8], "t": [-40, -60, 8]}],
         "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
         "noise": {"range_sigma": 0.3}, "shadows": {"projector_offset": [100, 0, 0]},
         "realism": {"level": "realistic"}, "seed": 5)",
      160);
  const int saved = omp_get_max_threads ();
  omp_set_num_threads (1);
  const sq::ScanResult a = render (text);
  omp_set_num_threads (2);
  const sq::ScanResult b = render (text);
  omp_set_num_threads (saved);
  const sq::ScanResult c = render (text, 2);
  ASSERT_EQ (a.cloud.size (), b.cloud.size ());
  EXPECT_TRUE (sameBits (a.cloud, b.cloud));
  EXPECT_TRUE (sameBits (a.cloud, c.cloud));
  for (std::size_t i = 0; i < a.parts.size (); ++i)
    EXPECT_EQ (a.parts[i].support, b.parts[i].support);
  // A different seed changes the noise and the deformations.
  std::string other = text;
  other.replace (other.find ("\"seed\": 5"), 9, "\"seed\": 6");
  const sq::ScanResult d = render (other);
  EXPECT_FALSE (sameBits (a.cloud, d.cloud));
}

TEST (RangeScanner, RealisticDiffersFromIdeal)
{
  const std::string base = R"("superquadrics": [{"a": [20, 15, 40], "e": [0.5, 1], "t": [0, 0, 40]}])";
  const sq::ScanResult ideal = render (sceneJson (base, 150));
  const sq::ScanResult real = render (sceneJson (base + R"(, "realism": {"level": "realistic"})", 150));
  const sq::ScanResult taper = render (sceneJson (base + R"(, "realism": {"taper": 0.5})", 150));
  const sq::Superquadric s (Vector3d (20, 15, 40), 0.5, 1.0, Vector3d (0, 0, 40));
  // Ideal: exactly on the superquadric.
  double max_ideal = 0.0, max_taper = 0.0;
  for (const auto &p : ideal.cloud.points)
    if (std::isfinite (p.x))
      max_ideal = std::max (max_ideal, s.radialDistance (Vector3d (p.x, p.y, p.z)));
  for (const auto &p : taper.cloud.points)
    if (std::isfinite (p.x))
      max_taper = std::max (max_taper, s.radialDistance (Vector3d (p.x, p.y, p.z)));
  EXPECT_LT (max_ideal, 1e-3);
  EXPECT_GT (max_taper, 1.0);
  EXPECT_EQ (taper.parts[0].model.toParameters (), s.toParameters ()); // taper only: no size/shape jitter
  EXPECT_NE (real.parts[0].model.toParameters (), s.toParameters ());
  ASSERT_EQ (real.deformations.size (), 1u);
  EXPECT_FALSE (real.deformations[0].isIdentity ());
}

TEST (PartDeformation, RealisticHitsAreFirstRoots)
{
  // Strongly deformed parts (all perturbations at twice the realistic level): every hit is on the deformed
  // surface with nothing inside before it, and every miss is a miss on a dense sampling of the ray.
  sq::DeformationLevels levels = sq::DeformationLevels::realistic ();
  levels.taper = 0.4;
  levels.bend = 0.2;
  levels.bumps = 0.04;
  std::mt19937 rng (21);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 20; ++k)
  {
    const double e1 = k % 4 == 0 ? 0.1 : 0.3 + 0.4 * (k % 3), e2 = k % 5 == 0 ? 0.1 : 1.0;
    const sq::Superquadric ideal (Vector3d (5 + k % 3 * 3, 6, 10 + k % 4 * 3), e1, e2, Vector3d (u (rng), u (rng), u (rng)) * 10,
                                  sq::rotationFromEulerZYZ (u (rng) * 3, u (rng) * 1.5 + 1.5, u (rng) * 3));
    const sq::DeformedSuperquadric part = sq::makeDeformedPart (ideal, levels, 1000 + k);
    for (int i = 0; i < 60; ++i)
    {
      const Vector3d c = part.superquadric ().getTranslation ();
      const Vector3d o = c + Vector3d (u (rng), u (rng), u (rng)).normalized () * 60.0;
      const Vector3d d = (c + Vector3d (u (rng), u (rng), u (rng)) * 14.0 - o).normalized ();
      double t;
      const int dense = 6000;
      if (part.intersectRay (o, d, 0.0, 200.0, t))
      {
        ++hits;
        EXPECT_NEAR (part.logInsideOutside (o + t * d), 0.0, 1e-6);
        for (int s = 1; s < dense; ++s)
          ASSERT_GT (part.logInsideOutside (o + (t * s / dense) * d), 0.0) << k << " " << i;
      }
      else
      {
        ++misses;
        for (int s = 0; s <= dense; ++s)
          ASSERT_GT (part.logInsideOutside (o + (120.0 * s / dense) * d), 0.0) << k << " " << i;
      }
    }
  }
  EXPECT_GT (hits, 200);
  EXPECT_GT (misses, 50);
}

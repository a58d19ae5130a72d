/*
 * Free-space reasoning over a range image (FreeSpaceCheck): surfaces the sensor looked through, surfaces it saw,
 * surfaces hidden behind what it saw, rays outside the image; bad observations.
 */
#include <pcl/superquadric/recognition/free_space_check.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
constexpr int kSide = 100;
constexpr double kHalfAngle = 0.3; // radians: rays span tan(+-0.3) in x and y

/** An organized 100 x 100 "scan" from the origin: each ray hits the sphere (if any) or the plane z = 100. */
Eigen::Matrix3Xd
scan (bool with_sphere, const Vector3d &centre = Vector3d (0, 0, 50), double radius = 5.0)
{
  Eigen::Matrix3Xd points (3, kSide * kSide);
  for (int v = 0; v < kSide; ++v)
    for (int u = 0; u < kSide; ++u)
    {
      const double ax = -kHalfAngle + 2.0 * kHalfAngle * u / (kSide - 1);
      const double ay = -kHalfAngle + 2.0 * kHalfAngle * v / (kSide - 1);
      const Vector3d d = Vector3d (std::tan (ax), std::tan (ay), 1.0).normalized ();
      double t = 100.0 / d.z ();
      if (with_sphere)
      {
        // |t d - c|^2 = r^2
        const double b = d.dot (centre);
        const double disc = b * b - (centre.squaredNorm () - radius * radius);
        if (disc >= 0.0)
          t = std::min (t, b - std::sqrt (disc));
      }
      points.col (v * kSide + u) = t * d;
    }
  return points;
}

std::vector<sq::SurfaceSample>
sphereSamples (const Vector3d &centre, double radius)
{
  const sq::Superquadric sphere (Vector3d::Constant (radius), 1.0, 1.0, centre, Eigen::Matrix3d::Identity ());
  return sq::sampleSurfaceUniform (sphere, 600, 3);
}

sq::FreeSpaceCheck
observe (const Eigen::Matrix3Xd &points)
{
  sq::FreeSpaceCheck check;
  std::string error;
  EXPECT_TRUE (check.setObservation (points, Vector3d::Zero (), error)) << error;
  return check;
}

/** The rule of FreeSpaceCheck::evaluate for one sample, its rays found by a k-d tree over every ray (its earlier
  * implementation): 0 violating, 1 explained, 2 occluded, 3 no data, 4 back-facing. */
int
classifyByKdTree (const pcl::KdTreeFLANN<pcl::PointXYZ> &tree, const std::vector<float> &range,
                  const sq::SurfaceSample &s, double max_chord, int k, double margin)
{
  const Vector3d ray = s.point;
  const double r = ray.norm ();
  const Vector3d u = ray / r;
  if (!(-u.dot (s.normal) >= 0.5))
    return 4;
  std::vector<int> index (k);
  std::vector<float> sqr (k);
  const int found = tree.nearestKSearch (
      pcl::PointXYZ (static_cast<float> (u.x ()), static_cast<float> (u.y ()), static_cast<float> (u.z ())), k, index,
      sqr);
  if (found < 1 || std::sqrt (static_cast<double> (sqr[0])) > max_chord)
    return 3;
  const double seen = range[index[0]];
  double low = seen, high = seen;
  for (int i = 1; i < found && std::sqrt (static_cast<double> (sqr[i])) <= 2.0 * max_chord; ++i)
  {
    low = std::min (low, static_cast<double> (range[index[i]]));
    high = std::max (high, static_cast<double> (range[index[i]]));
  }
  const double local = std::max (margin, high - low);
  return seen > r + local ? 0 : seen < r - local ? 2 : 1;
}

int
classOf (const sq::FreeSpaceCounts &c)
{
  return c.violating ? 0 : c.explained ? 1 : c.occluded ? 2 : c.no_data ? 3 : 4;
}
} // namespace

TEST (FreeSpaceCheck, AngularSpacingIsTheImagesRaySpacing)
{
  const sq::FreeSpaceCheck check = observe (scan (true));
  ASSERT_TRUE (check.isReady ());
  // Neighbouring rays differ by 0.6 / 99 rad in one angle (a little less away from the centre of the image).
  const double step = 2.0 * kHalfAngle / (kSide - 1);
  EXPECT_GT (check.getAngularSpacing (), 0.8 * step);
  EXPECT_LT (check.getAngularSpacing (), 1.05 * step);
}

TEST (FreeSpaceCheck, TheObservedSurfaceIsExplained)
{
  const sq::FreeSpaceCheck check = observe (scan (true));
  const sq::FreeSpaceCounts c = check.evaluate (sphereSamples (Vector3d (0, 0, 50), 5.0), 2.5);
  EXPECT_GT (c.observed (), 100u); // a cap of about a quarter of the sphere faces the sensor (cosine >= 0.5)
  EXPECT_GT (c.back_facing, 400u); // the far half and the silhouette band are not judged
  EXPECT_LT (c.violatingFraction (), 0.02);
  EXPECT_GE (c.explained, c.observed () * 95 / 100);
  EXPECT_EQ (c.no_data, 0u);
}

TEST (FreeSpaceCheck, ASurfaceWhereTheSensorLookedThroughViolates)
{
  // The sphere is claimed where the sensor saw the plane behind it.
  const sq::FreeSpaceCheck empty = observe (scan (false));
  const sq::FreeSpaceCounts c = empty.evaluate (sphereSamples (Vector3d (0, 0, 50), 5.0), 2.5);
  EXPECT_GT (c.observed (), 100u); // a cap of about a quarter of the sphere faces the sensor (cosine >= 0.5)
  EXPECT_GT (c.violatingFraction (), 0.99);
  // Beside the real sphere: the same.
  const sq::FreeSpaceCheck seen = observe (scan (true));
  EXPECT_GT (seen.evaluate (sphereSamples (Vector3d (12, 0, 50), 5.0), 2.5).violatingFraction (), 0.95);
  // Half overlapping the real one: about half of its visible surface is in free space.
  const double half = seen.evaluate (sphereSamples (Vector3d (5, 0, 50), 5.0), 2.5).violatingFraction ();
  EXPECT_GT (half, 0.2);
  EXPECT_LT (half, 0.8);
}

TEST (FreeSpaceCheck, TheSensorsOwnDepthStepsAreNotFreeSpace)
{
  // Depth in steps of 3 (a Kinect's disparity steps): every other pixel 1.5 farther, every other 1.5 nearer. With a
  // margin of 0.5 a fixed comparison would put a third of the observed sphere in free space; the spread of the
  // ranges around each ray absorbs the steps. Where the sensor saw the plane far behind, it is still free space.
  auto stepped = [] (bool with_sphere) {
    Eigen::Matrix3Xd points = scan (with_sphere);
    for (Eigen::Index i = 0; i < points.cols (); ++i)
    {
      const int u = static_cast<int> (i % kSide), v = static_cast<int> (i / kSide);
      const double r = points.col (i).norm ();
      points.col (i) *= (r + ((u + v) % 2 ? 1.5 : -1.5)) / r;
    }
    return points;
  };
  const auto samples = sphereSamples (Vector3d (0, 0, 50), 5.0);
  const sq::FreeSpaceCounts seen = observe (stepped (true)).evaluate (samples, 0.5);
  EXPECT_GT (seen.observed (), 100u);
  EXPECT_LT (seen.violatingFraction (), 0.02);
  sq::FreeSpaceCheck single = observe (stepped (true));
  single.setNeighbours (1); // no spread: the steps show
  EXPECT_GT (single.evaluate (samples, 0.5).violatingFraction (), 0.2);
  EXPECT_GT (observe (stepped (false)).evaluate (samples, 0.5).violatingFraction (), 0.99);
}

TEST (FreeSpaceCheck, AHiddenSurfaceIsOccludedNotViolating)
{
  const sq::FreeSpaceCheck check = observe (scan (true));
  // Entirely behind the observed sphere (angular radius 0.043 rad < 0.1 rad of the sphere in front).
  const sq::FreeSpaceCounts c = check.evaluate (sphereSamples (Vector3d (0, 0, 70), 3.0), 1.5);
  EXPECT_GT (c.observed (), 100u);
  EXPECT_EQ (c.violating, 0u);
  EXPECT_EQ (c.occluded, c.observed ());
  // Behind the plane: occluded too.
  EXPECT_EQ (check.evaluate (sphereSamples (Vector3d (20, 0, 150), 5.0), 2.5).violating, 0u);
}

TEST (FreeSpaceCheck, RaysOutsideTheImageHaveNoData)
{
  const sq::FreeSpaceCheck check = observe (scan (true));
  const sq::FreeSpaceCounts c = check.evaluate (sphereSamples (Vector3d (0, 80, 50), 5.0), 2.5);
  EXPECT_EQ (c.observed (), 0u);
  EXPECT_GT (c.no_data, 100u);
  EXPECT_EQ (c.violatingFraction (), 0.0);
}

TEST (FreeSpaceCheck, PointOrderDoesNotMatter)
{
  Eigen::Matrix3Xd points = scan (true);
  const sq::FreeSpaceCounts a = observe (points).evaluate (sphereSamples (Vector3d (4, 1, 49), 5.0), 1.0);
  std::vector<int> order (points.cols ());
  for (int i = 0; i < points.cols (); ++i)
    order[i] = i;
  std::shuffle (order.begin (), order.end (), std::mt19937 (5));
  Eigen::Matrix3Xd shuffled (3, points.cols ());
  for (int i = 0; i < points.cols (); ++i)
    shuffled.col (i) = points.col (order[i]);
  const sq::FreeSpaceCounts b = observe (shuffled).evaluate (sphereSamples (Vector3d (4, 1, 49), 5.0), 1.0);
  EXPECT_EQ (a.violating, b.violating);
  EXPECT_EQ (a.explained, b.explained);
  EXPECT_EQ (a.occluded, b.occluded);
  EXPECT_EQ (a.no_data, b.no_data);
  EXPECT_GT (a.violating, 0u);
}

TEST (FreeSpaceCheck, BadObservationsAreRefusedWithAReason)
{
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  sq::FreeSpaceCheck check;
  std::string error;
  EXPECT_FALSE (check.setObservation (Eigen::Matrix3Xd (3, 0), Vector3d::Zero (), error));
  EXPECT_FALSE (error.empty ());
  EXPECT_FALSE (check.setObservation (Eigen::Matrix3Xd::Constant (3, 50, nan), Vector3d::Zero (), error));
  EXPECT_FALSE (check.setObservation (Eigen::Matrix3Xd::Zero (3, 50), Vector3d::Zero (), error)); // at the origin
  Eigen::Matrix3Xd one_ray (3, 3);
  one_ray << 0, 0, 0, 0, 0, 0, 1, 2, 3; // three points on one ray
  error.clear ();
  EXPECT_FALSE (check.setObservation (one_ray, Vector3d::Zero (), error));
  EXPECT_FALSE (error.empty ());
  EXPECT_FALSE (check.setObservation (scan (true), Vector3d (nan, 0, 0), error));
  EXPECT_FALSE (check.isReady ());
  // Not ready: nothing is observed, nothing violates.
  const auto samples = sphereSamples (Vector3d (0, 0, 50), 5.0);
  const sq::FreeSpaceCounts c = check.evaluate (samples, 1.0);
  EXPECT_EQ (c.no_data, samples.size ());
  EXPECT_EQ (c.violatingFraction (), 0.0);
  // NaN columns among good ones are skipped.
  Eigen::Matrix3Xd mixed = scan (true);
  mixed.col (17) = Vector3d::Constant (nan);
  EXPECT_TRUE (check.setObservation (mixed, Vector3d::Zero (), error)) << error;
}

TEST (FreeSpaceCheck, FindsTheSameRaysAsASearchOverEveryRay)
{
  // An unorganized observation: rays in random directions within a cone, ranges from a wavy surface with depth
  // steps; samples at random ranges with random normals. Every sample is classified as a k-d tree over all the rays
  // classifies it, for several tolerances (the grid is rebuilt when the tolerance changes) and neighbour counts.
  std::mt19937 rng (11);
  std::uniform_real_distribution<double> unit (-1.0, 1.0);
  const int n = 20000;
  Eigen::Matrix3Xd points (3, n);
  pcl::PointCloud<pcl::PointXYZ>::Ptr directions (new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<float> range;
  for (int i = 0; i < n; ++i)
  {
    const Vector3d d = Vector3d (0.5 * unit (rng), 0.5 * unit (rng), 1.0).normalized ();
    const double r = 100.0 + 10.0 * std::sin (20.0 * d.x ()) + (d.y () > 0.1 ? 15.0 : 0.0) + 0.5 * unit (rng);
    points.col (i) = r * d;
    const Vector3d u = points.col (i).normalized ();
    directions->push_back (pcl::PointXYZ (static_cast<float> (u.x ()), static_cast<float> (u.y ()),
                                          static_cast<float> (u.z ())));
    range.push_back (static_cast<float> (points.col (i).norm ()));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setSortedResults (true);
  tree.setInputCloud (directions);
  std::vector<sq::SurfaceSample> samples;
  for (int i = 0; i < 2000; ++i)
  {
    sq::SurfaceSample s;
    // Some beyond the cone (no data), most within it, at ranges around the surface's.
    const Vector3d d = Vector3d (0.6 * unit (rng), 0.6 * unit (rng), 1.0).normalized ();
    s.point = (105.0 + 20.0 * unit (rng)) * d;
    s.normal = (-d + 0.8 * Vector3d (unit (rng), unit (rng), unit (rng))).normalized ();
    samples.push_back (s);
  }
  sq::FreeSpaceCheck check = observe (points);
  ASSERT_TRUE (check.isReady ());
  int compared = 0;
  int seen[5] = {0, 0, 0, 0, 0};
  for (const double tolerance : {1.5, 0.5, 6.0})
    for (const int neighbours : {9, 1, 25})
    {
      check.setAngularTolerance (tolerance);
      check.setNeighbours (neighbours);
      const double max_chord = tolerance * check.getAngularSpacing ();
      for (const sq::SurfaceSample &s : samples)
      {
        const int expected = classifyByKdTree (tree, range, s, max_chord, neighbours, 0.3);
        ASSERT_EQ (classOf (check.evaluate ({s}, 0.3)), expected)
            << "tolerance " << tolerance << ", neighbours " << neighbours << ", sample " << s.point.transpose ();
        ++seen[expected];
        ++compared;
      }
    }
  EXPECT_EQ (compared, 9 * 2000);
  // Every class occurs, so the comparison covers each branch.
  for (const int count : seen)
    EXPECT_GT (count, 100);
}

TEST (FreeSpaceCheck, ACloudGivesTheSameObservationAsItsPoints)
{
  // A PointCloud, its sensor origin away from (0, 0, 0) and a NaN point among the others, against the matrix of its
  // points and that origin.
  const Vector3d origin (3, -2, 1);
  const Eigen::Matrix3Xd points = scan (true).colwise () + origin;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    cloud.push_back (pcl::PointXYZ (static_cast<float> (points (0, i)), static_cast<float> (points (1, i)),
                                    static_cast<float> (points (2, i))));
  cloud[17].x = cloud[17].y = cloud[17].z = std::numeric_limits<float>::quiet_NaN ();
  cloud.sensor_origin_ = Eigen::Vector4f (3, -2, 1, 0);
  Eigen::Matrix3Xd as_points (3, cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
    as_points.col (static_cast<Eigen::Index> (i)) = cloud[i].getVector3fMap ().cast<double> ();
  sq::FreeSpaceCheck from_cloud, from_points;
  std::string error;
  ASSERT_TRUE (from_cloud.setObservation (cloud, error)) << error;
  ASSERT_TRUE (from_points.setObservation (as_points, origin, error)) << error;
  EXPECT_EQ (from_cloud.getOrigin (), origin);
  EXPECT_EQ (from_cloud.getAngularSpacing (), from_points.getAngularSpacing ());
  auto samples = sphereSamples (Vector3d (5, 0, 50), 5.0);
  for (sq::SurfaceSample &s : samples)
    s.point += origin;
  const sq::FreeSpaceCounts a = from_cloud.evaluate (samples, 2.5), b = from_points.evaluate (samples, 2.5);
  EXPECT_EQ (a.violating, b.violating);
  EXPECT_EQ (a.explained, b.explained);
  EXPECT_EQ (a.occluded, b.occluded);
  EXPECT_GT (a.violating, 0u);
  EXPECT_GT (a.explained, 0u);
  // An empty cloud is refused with a reason.
  EXPECT_FALSE (from_cloud.setObservation (pcl::PointCloud<pcl::PointXYZ> (), error));
  EXPECT_FALSE (error.empty ());
}

/*
 * The contract every part model family must keep, as the segmenter relies on it: one typed suite over every
 * family and the common point types. A new family adds a FamilyTraits specialisation and a line to Cases.
 */
#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include "synthetic_clouds.h"

#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <unistd.h>

using namespace pcl::superquadric;

namespace
{
/** Points exactly on a model of the family, in a random pose, at scale about 1. */
template <typename Family>
struct FamilyTraits;

template <>
struct FamilyTraits<SuperquadricFamily>
{
  static Eigen::Matrix3Xd
  exactSample (std::mt19937 &rng)
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, Eigen::Vector3d (0.2, -0.4, 3.0),
                           test::randomRotation (rng));
    return test::toMatrix (sampleSurfaceUniform (sq, 800, rng ()));
  }

  /** Points of the parametric surface at random angles, and the true unit normals there. */
  static std::pair<Eigen::Matrix3Xd, Eigen::Matrix3Xd>
  sampleWithNormals (std::mt19937 &rng)
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, Eigen::Vector3d (0.2, -0.4, 3.0),
                           test::randomRotation (rng));
    std::uniform_real_distribution<double> eta (-1.55, 1.55), omega (-3.14, 3.14);
    Eigen::Matrix3Xd points (3, 800), normals (3, 800);
    for (Eigen::Index i = 0; i < points.cols (); ++i)
    {
      const double a = eta (rng), b = omega (rng);
      points.col (i) = sq.surfacePoint (a, b);
      normals.col (i) = sq.surfaceNormal (a, b);
    }
    return {points, normals};
  }
};

template <>
struct FamilyTraits<PlaneFamily>
{
  static Eigen::Matrix3Xd
  exactSample (std::mt19937 &rng)
  {
    return sampleWithNormals (rng).first;
  }

  /** Points of a plane patch in a random pose, and its normal at each. */
  static std::pair<Eigen::Matrix3Xd, Eigen::Matrix3Xd>
  sampleWithNormals (std::mt19937 &rng)
  {
    const Eigen::Matrix3d r = test::randomRotation (rng);
    std::uniform_real_distribution<double> u (-1.0, 1.0);
    Eigen::Matrix3Xd m (3, 500);
    for (Eigen::Index i = 0; i < m.cols (); ++i)
      m.col (i) = Eigen::Vector3d (0.5, 1.0, 2.0) + r * Eigen::Vector3d (1.5 * u (rng), 0.7 * u (rng), 0.0);
    Eigen::Matrix3Xd normals (3, m.cols ());
    normals.colwise () = r.col (2);
    return {m, normals};
  }
};

template <typename FamilyT, typename PointT>
struct Case
{
  using Family = FamilyT;
  using Point = PointT;
};

/** The points as a PCL cloud of the case's point type, with a NaN point every tenth point (organized-cloud
  * style), converted back the way the segmenter does. */
template <typename PointT>
Eigen::Matrix3Xd
throughCloud (const Eigen::Matrix3Xd &points)
{
  pcl::PointCloud<PointT> cloud;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
  {
    PointT p;
    p.getVector3fMap () = points.col (i).cast<float> ();
    cloud.push_back (p);
    if (i % 10 == 0)
    {
      PointT nan_point;
      nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN ();
      cloud.push_back (nan_point);
    }
  }
  return toPointMatrix (cloud);
}

double
maxDistance (const PartModel &model, const Eigen::Matrix3Xd &points)
{
  double worst = 0.0;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    worst = std::max (worst, model.distance (points.col (i)));
  return worst;
}
} // namespace

template <typename C>
class PartModelContract : public ::testing::Test
{
protected:
  typename C::Family family;
  std::mt19937 rng {7};
};

using Cases = ::testing::Types<Case<SuperquadricFamily, pcl::PointXYZ>, Case<SuperquadricFamily, pcl::PointXYZRGB>,
                               Case<SuperquadricFamily, pcl::PointNormal>, Case<PlaneFamily, pcl::PointXYZ>,
                               Case<PlaneFamily, pcl::PointXYZRGB>, Case<PlaneFamily, pcl::PointNormal>>;
TYPED_TEST_SUITE (PartModelContract, Cases);

TYPED_TEST (PartModelContract, FitsItsOwnKindExactly)
{
  const Eigen::Matrix3Xd points = throughCloud<typename TypeParam::Point> (
      FamilyTraits<typename TypeParam::Family>::exactSample (this->rng));
  const auto model = this->family.fit (points, nullptr);
  ASSERT_TRUE (model) << this->family.name ();
  EXPECT_EQ (model->type (), this->family.type ());
  EXPECT_LT (maxDistance (*model, points), 1e-4); // float storage of the cloud: ~1e-7 relative
  EXPECT_GT (model->parameterCount (), 0u);
  EXPECT_EQ (model->parameterCount (), this->family.parameterCount ());
}

TYPED_TEST (PartModelContract, DistanceIsFiniteAndNonNegativeEverywhere)
{
  const auto model = this->family.fit (FamilyTraits<typename TypeParam::Family>::exactSample (this->rng), nullptr);
  ASSERT_TRUE (model);
  std::uniform_real_distribution<double> u (-10.0, 10.0);
  for (int k = 0; k < 500; ++k)
  {
    const Eigen::Vector3d p (u (this->rng), u (this->rng), u (this->rng));
    const double d = model->distance (p);
    EXPECT_TRUE (std::isfinite (d));
    EXPECT_GE (d, 0.0);
  }
  EXPECT_TRUE (std::isfinite (model->distance (Eigen::Vector3d (1e12, -1e12, 1e12))));
}

TYPED_TEST (PartModelContract, NormalIsTheSurfaceNormalAtItsPoints)
{
  const auto sample = FamilyTraits<typename TypeParam::Family>::sampleWithNormals (this->rng);
  const auto model = this->family.fit (throughCloud<typename TypeParam::Point> (sample.first), nullptr);
  ASSERT_TRUE (model);
  for (Eigen::Index i = 0; i < sample.first.cols (); ++i)
  {
    const Eigen::Vector3d n = model->normal (sample.first.col (i));
    ASSERT_NEAR (n.norm (), 1.0, 1e-9);
    ASSERT_GT (std::abs (n.dot (sample.second.col (i))), 0.99) << "point " << i;
  }
  // Finite and unit far from the surface too.
  std::uniform_real_distribution<double> u (-10.0, 10.0);
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Vector3d n = model->normal (Eigen::Vector3d (u (this->rng), u (this->rng), u (this->rng)));
    ASSERT_TRUE (n.allFinite ());
    ASSERT_NEAR (n.norm (), 1.0, 1e-9);
  }
}

TYPED_TEST (PartModelContract, TooFewOrDegeneratePointsGiveNoModel)
{
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  EXPECT_FALSE (this->family.fit (points.leftCols (this->family.minimumPoints () - 1), nullptr));
  EXPECT_FALSE (this->family.fit (Eigen::Matrix3Xd (3, 0), nullptr));
  Eigen::Matrix3Xd same (3, 100);
  same.colwise () = Eigen::Vector3d (1.0, 2.0, 3.0);
  EXPECT_FALSE (this->family.fit (same, nullptr));
  Eigen::Matrix3Xd with_nan = points;
  with_nan (0, 3) = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_FALSE (this->family.fit (with_nan, nullptr));
}

TYPED_TEST (PartModelContract, WarmStartFromItsOwnResultStaysPut)
{
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  const auto first = this->family.fit (points, nullptr);
  ASSERT_TRUE (first);
  const auto again = this->family.fit (points, first.get ());
  ASSERT_TRUE (again);
  EXPECT_LT (maxDistance (*again, points), 1e-5);
}

TYPED_TEST (PartModelContract, RefineFitsItsOwnKindAndIsNoWorseThanAPoorStart)
{
  // The final fit of a part: from its own exact fit it stays on the surface; from a poor start (the fit of a
  // fifth of the points, shifted) it still reaches the surface, or at least does not lose to the start.
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  const auto first = this->family.fit (points, nullptr);
  ASSERT_TRUE (first);
  const auto again = this->family.refine (points, *first);
  ASSERT_TRUE (again);
  EXPECT_EQ (again->type (), this->family.type ());
  EXPECT_LT (maxDistance (*again, points), 1e-4);
  Eigen::Matrix3Xd part = points.leftCols (points.cols () / 5);
  part.row (0).array () += 0.3;
  const auto poor = this->family.fit (part, nullptr);
  ASSERT_TRUE (poor);
  const auto refined = this->family.refine (points, *poor);
  ASSERT_TRUE (refined);
  EXPECT_LE (maxDistance (*refined, points), std::max (1e-4, maxDistance (*poor, points)));
  EXPECT_FALSE (this->family.refine (points.leftCols (this->family.minimumPoints () - 1), *first));
}

TYPED_TEST (PartModelContract, RefineSeenFromAViewPointStillFitsExactPoints)
{
  // The view point (the sensor's position) lets a family use the line of sight (the superquadric family's depth
  // prior); points exactly on a model of the family are still fitted exactly, from whichever side they are seen.
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  const auto first = this->family.fit (points, nullptr);
  ASSERT_TRUE (first);
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  for (const Eigen::Vector3d &direction : {Eigen::Vector3d (0.0, 0.0, -1.0), Eigen::Vector3d (1.0, 1.0, 0.5)})
  {
    const auto seen = this->family.refine (points, *first, centre + 10.0 * direction.normalized ());
    ASSERT_TRUE (seen);
    EXPECT_EQ (seen->type (), this->family.type ());
    EXPECT_LT (maxDistance (*seen, points), 1e-4);
  }
}

TYPED_TEST (PartModelContract, DeterministicAndThreadSafe)
{
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  std::vector<Superquadric::ParameterVector> results (8);
#pragma omp parallel for num_threads(2)
  for (int k = 0; k < 8; ++k)
  {
    const auto model = this->family.fit (points, nullptr);
    const SuperquadricPart part = model->toPart ();
    Superquadric::ParameterVector p;
    p << part.model.getSize (), part.model.getEpsilon1 (), part.model.getEpsilon2 (), part.model.getTranslation (),
        part.model.getRotation ().col (0);
    results[k] = p;
  }
  for (int k = 1; k < 8; ++k)
    EXPECT_EQ (results[k], results[0]);
}

TYPED_TEST (PartModelContract, PartRoundTripsThroughSuperquadricPCD)
{
  const Eigen::Matrix3Xd points = FamilyTraits<typename TypeParam::Family>::exactSample (this->rng);
  const auto model = this->family.fit (points, nullptr);
  ASSERT_TRUE (model);
  SuperquadricPart part = model->toPart ();
  part.label = 7;
  EXPECT_EQ (part.type, this->family.type ());
  const std::string path = ::testing::TempDir () + "contract_" + std::to_string (::getpid ()) + "_" +
                           this->family.name () + ".pcd";
  std::string error;
  ASSERT_TRUE (saveSuperquadricPCD (path, {part}, error)) << error;
  std::vector<SuperquadricPart> back;
  ASSERT_TRUE (loadSuperquadricPCD (path, back, error)) << error;
  std::remove (path.c_str ());
  ASSERT_EQ (back.size (), 1u);
  EXPECT_EQ (back[0].type, this->family.type ());
  EXPECT_EQ (back[0].label, 7u);
  const auto restored = makePartModel (back[0]);
  ASSERT_TRUE (restored);
  const auto copy = model->clone ();
  for (Eigen::Index i = 0; i < points.cols (); i += 25)
  {
    EXPECT_NEAR (restored->distance (points.col (i)), model->distance (points.col (i)), 1e-4);
    EXPECT_DOUBLE_EQ (copy->distance (points.col (i)), model->distance (points.col (i)));
  }
}

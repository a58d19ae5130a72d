/*
 * SampleConsensusModelSuperquadric with PCL's own estimators, and the sample-consensus model contract.
 */
#include <pcl/superquadric/fitting/sample_consensus_model_superquadric.h>

#include "synthetic_clouds.h"

#include <pcl/point_types.h>
#include <pcl/common/point_tests.h>
#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include <gtest/gtest.h>

#include <random>

using namespace pcl::superquadric;

namespace
{
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
toCloud (const Eigen::Matrix3Xd &points, bool add_nans = false)
{
  typename pcl::PointCloud<PointT>::Ptr cloud (new pcl::PointCloud<PointT>);
  for (Eigen::Index i = 0; i < points.cols (); ++i)
  {
    PointT p;
    p.getVector3fMap () = points.col (i).cast<float> ();
    cloud->push_back (p);
    if (add_nans && i % 10 == 0)
    {
      PointT nan_point;
      nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN ();
      cloud->push_back (nan_point);
    }
  }
  return cloud;
}

Superquadric
truth ()
{
  std::mt19937 rng (4);
  return Superquadric (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, Eigen::Vector3d (0.5, 1.0, 4.0),
                       test::randomRotation (rng));
}
} // namespace

template <typename PointT>
class SacModelContract : public ::testing::Test
{};
using PointTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZRGB, pcl::PointNormal>;
TYPED_TEST_SUITE (SacModelContract, PointTypes);

TYPED_TEST (SacModelContract, CountEqualsSelectionAndFillsErrors)
{
  const auto cloud = toCloud<TypeParam> (test::withOutliers (test::noisySurface (truth (), 1000, 0.01, 1), 0.3, 1.5, 2));
  SampleConsensusModelSuperquadric<TypeParam> model (cloud);
  const Eigen::VectorXf coefficients = SampleConsensusModelSuperquadric<TypeParam>::toCoefficients (truth ());
  for (double threshold : {0.01, 0.05, 0.2})
  {
    pcl::Indices inliers;
    model.selectWithinDistance (coefficients, threshold, inliers);
    EXPECT_EQ (model.countWithinDistance (coefficients, threshold), inliers.size ());
    std::vector<double> distances;
    model.getDistancesToModel (coefficients, distances);
    std::size_t below = 0;
    for (double d : distances)
      below += d < threshold;
    EXPECT_EQ (below, inliers.size ());
  }
  EXPECT_EQ (model.getSampleSize (), 11u);
  EXPECT_EQ (model.getModelSize (), 11u);
  EXPECT_EQ (model.getModelType (), SACMODEL_SUPERQUADRIC);
  EXPECT_EQ (model.getClassName (), "SampleConsensusModelSuperquadric");
  EXPECT_TRUE (isSuperquadricModel (model));
  pcl::SampleConsensusModelSphere<TypeParam> sphere (cloud);
  EXPECT_FALSE (isSuperquadricModel (sphere));
  EXPECT_NE (sphere.getModelType (), model.getModelType ());
}

TYPED_TEST (SacModelContract, DefaultFitOptionsAreTheModelsOwn)
{
  // The model starts from defaultFitOptions (), and setting them back changes nothing; FitOptions {} is the
  // fitter's default (100 iterations), not the model's (30).
  const auto cloud = toCloud<TypeParam> (test::noisySurface (truth (), 200, 0.005, 3));
  SampleConsensusModelSuperquadric<TypeParam> model (cloud);
  const FitOptions defaults = SampleConsensusModelSuperquadric<TypeParam>::defaultFitOptions ();
  EXPECT_EQ (model.getFitOptions ().max_iterations, defaults.max_iterations);
  EXPECT_EQ (defaults.max_iterations, 30);
  EXPECT_NE (FitOptions ().max_iterations, defaults.max_iterations);
  FitOptions changed = defaults;
  changed.cost = FitCost::APPROXIMATE_DISTANCE;
  model.setFitOptions (changed);
  EXPECT_EQ (model.getFitOptions ().max_iterations, 30);
  EXPECT_EQ (model.getFitOptions ().cost, FitCost::APPROXIMATE_DISTANCE);
}

TYPED_TEST (SacModelContract, OptimizeAcceptsSameVectorInAndOut)
{
  const auto cloud = toCloud<TypeParam> (test::noisySurface (truth (), 800, 0.005, 3));
  SampleConsensusModelSuperquadric<TypeParam> model (cloud);
  Superquadric guess = truth ();
  guess.setSize (guess.getSize () * 1.1);
  Eigen::VectorXf separate_out;
  const Eigen::VectorXf in = SampleConsensusModelSuperquadric<TypeParam>::toCoefficients (guess);
  pcl::Indices all (cloud->size ());
  std::iota (all.begin (), all.end (), 0);
  model.optimizeModelCoefficients (all, in, separate_out);
  Eigen::VectorXf aliased = in;
  model.optimizeModelCoefficients (all, aliased, aliased);
  EXPECT_TRUE (aliased.isApprox (separate_out));
  EXPECT_LT (model.countWithinDistance (in, 0.02), model.countWithinDistance (aliased, 0.02));
}

TYPED_TEST (SacModelContract, InvalidCoefficientsAreRejectedQuietly)
{
  const auto cloud = toCloud<TypeParam> (test::noisySurface (truth (), 200, 0.0, 3));
  SampleConsensusModelSuperquadric<TypeParam> model (cloud);
  Eigen::VectorXf bad = SampleConsensusModelSuperquadric<TypeParam>::toCoefficients (truth ());
  bad[0] = -1.0f;
  EXPECT_EQ (model.countWithinDistance (bad, 1.0), 0u);
  Eigen::VectorXf wrong_size (4);
  wrong_size.setOnes ();
  EXPECT_EQ (model.countWithinDistance (wrong_size, 1.0), 0u);
}

TEST (SacModel, RansacRecoversSuperquadricWithHalfOutliers)
{
  const Superquadric t = truth ();
  const auto cloud = toCloud<pcl::PointXYZ> (test::withOutliers (test::noisySurface (t, 1000, 0.01, 5), 0.5, 1.5, 6), true);
  // Organized-cloud style input: NaNs present, finite indices passed.
  pcl::Indices finite;
  for (std::size_t i = 0; i < cloud->size (); ++i)
    if (pcl::isFinite ((*cloud)[i]))
      finite.push_back (static_cast<pcl::index_t> (i));
  auto model = std::make_shared<SampleConsensusModelSuperquadric<pcl::PointXYZ>> (cloud, finite);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac (model, 0.05);
  ransac.setMaxIterations (20000);
  ransac.setNumberOfThreads (2);
  ASSERT_TRUE (ransac.computeModel ());
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients (coefficients);
  pcl::Indices inliers;
  ransac.getInliers (inliers);
  Eigen::VectorXf refined;
  model->optimizeModelCoefficients (inliers, coefficients, refined);
  const Superquadric fitted = SampleConsensusModelSuperquadric<pcl::PointXYZ>::toSuperquadric (refined);
  EXPECT_LT (test::surfaceChamfer (fitted, t, 1500, 9), 1.5 * test::surfaceChamfer (t, t, 1500, 9));
  EXPECT_GT (model->countWithinDistance (refined, 0.05), 900u);
}

TEST (SacModel, SameSeedSameResult)
{
  const auto cloud = toCloud<pcl::PointXYZ> (test::withOutliers (test::noisySurface (truth (), 600, 0.01, 7), 0.2, 1.5, 8));
  Eigen::VectorXf first, second;
  for (Eigen::VectorXf *out : {&first, &second})
  {
    auto model = std::make_shared<SampleConsensusModelSuperquadric<pcl::PointXYZ>> (cloud);
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac (model, 0.05);
    ransac.setMaxIterations (300);
    ASSERT_TRUE (ransac.computeModel ());
    ransac.getModelCoefficients (*out);
  }
  EXPECT_EQ (first, second);
}

TEST (SacModel, WorksWithLeastMedianSquares)
{
  const auto cloud = toCloud<pcl::PointXYZ> (test::noisySurface (truth (), 300, 0.005, 9));
  auto model = std::make_shared<SampleConsensusModelSuperquadric<pcl::PointXYZ>> (cloud);
  pcl::LeastMedianSquares<pcl::PointXYZ> lmeds (model, 0.05);
  lmeds.setMaxIterations (50);
  EXPECT_TRUE (lmeds.computeModel ());
}

TEST (SacModel, DegenerateSamplesAreRejected)
{
  // All points on a plane: no sample can define a solid; RANSAC must fail cleanly.
  Eigen::Matrix3Xd plane (3, 300);
  std::mt19937 rng (2);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (int i = 0; i < 300; ++i)
    plane.col (i) = Eigen::Vector3d (u (rng), u (rng), 0.0);
  auto model = std::make_shared<SampleConsensusModelSuperquadric<pcl::PointXYZ>> (toCloud<pcl::PointXYZ> (plane));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac (model, 0.05);
  ransac.setMaxIterations (50);
  EXPECT_FALSE (ransac.computeModel ());
}

/*
 * Example: a superquadric as a PCL sample-consensus model, with PCL's own RandomSampleConsensus.
 *   ransac_superquadric cloud.pcd [threshold]
 * Shows: finite indices for clouds with NaNs, RANSAC with several threads, refinement on the inliers, and
 * the coefficient layout [a1 a2 a3 e1 e2 tx ty tz phi theta psi].
 */
#include <pcl/superquadric/fitting/sample_consensus_model_superquadric.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>

#include <iostream>

int
main (int argc, char **argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " cloud.pcd [threshold]\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPCDFile (argv[1], *cloud) != 0)
    return 1;
  pcl::Indices finite;
  for (std::size_t i = 0; i < cloud->size (); ++i)
    if (pcl::isXYZFinite ((*cloud)[i]))
      finite.push_back (static_cast<pcl::index_t> (i));
  const double threshold = argc > 2 ? std::atof (argv[2]) : 0.003;

  using Model = pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZ>;
  auto model = std::make_shared<Model> (cloud, finite);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac (model, threshold);
  ransac.setMaxIterations (5000);
  ransac.setNumberOfThreads (0); // all cores
  if (!ransac.computeModel ())
  {
    std::cerr << "RANSAC found no superquadric\n";
    return 1;
  }
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients (coefficients);
  pcl::Indices inliers;
  ransac.getInliers (inliers);
  model->optimizeModelCoefficients (inliers, coefficients, coefficients); // refit on the inliers
  std::cout << "inliers " << inliers.size () << " of " << finite.size () << "\n"
            << "superquadric " << Model::toSuperquadric (coefficients).toString () << "\n"
            << "coefficients " << coefficients.transpose () << "\n";
  return 0;
}

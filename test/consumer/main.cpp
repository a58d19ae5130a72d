#include <pcl/superquadric/fitting/sample_consensus_model_superquadric.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/common/surface_sampling.h>
#ifdef HAVE_VISUALIZATION
#include <pcl/superquadric/visualization/scene_renderer.h>
#endif
#include <pcl/point_types.h>

#include <iostream>

int
main ()
{
  const pcl::superquadric::Superquadric truth (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2);
  const auto samples = pcl::superquadric::sampleSurfaceUniform (truth, 500, 1);
  Eigen::Matrix3Xd points (3, samples.size ());
  for (std::size_t i = 0; i < samples.size (); ++i)
    points.col (i) = samples[i].point;
  const auto fit = pcl::superquadric::SuperquadricFitter ().fit (points);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZ> model (cloud);
#ifdef HAVE_VISUALIZATION
  pcl::superquadric::visualization::SceneRenderer renderer;
  (void) renderer;
#endif
  std::cout << "consumer: fitted volume " << fit.model.volume () << " (true " << truth.volume () << ")\n";
  return fit.success && std::abs (fit.model.volume () - truth.volume ()) < 0.02 * truth.volume () ? 0 : 1;
}

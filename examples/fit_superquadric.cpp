/*
 * Example: recover a superquadric from a PCD file with pcl::superquadric::SuperquadricFitter.
 *   fit_superquadric cloud.pcd
 * Shows: converting a PCL cloud (NaNs skipped) to the fitter's input, plain and outlier-robust fits, and the
 * quantities a fitted superquadric offers (volume, main axis, poles).
 */
#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <iostream>

int
main (int argc, char **argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " cloud.pcd\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile (argv[1], cloud) != 0)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 1;
  }
  const Eigen::Matrix3Xd points = pcl::superquadric::toPointMatrix (cloud);

  pcl::superquadric::FitOptions options; // Solina-Bajcsy cost (Eq. 4), e in [0.1, 1.9]
  for (bool robust : {false, true})
  {
    options.robust = robust;
    const pcl::superquadric::SuperquadricFitter fitter (options);
    const pcl::superquadric::FitResult fit = fitter.fit (points);
    if (!fit.success)
    {
      std::cerr << "fit failed: " << fit.message << "\n";
      return 1;
    }
    const auto &sq = fit.model;
    const auto poles = sq.poles ();
    std::cout << (robust ? "robust: " : "plain:  ") << sq.toString () << "\n"
              << "        rms distance " << fit.rms_distance << ", " << fit.iterations << " iterations, volume "
              << sq.volume () << "\n        main axis " << sq.minimalInertiaAxis ().transpose () << ", poles "
              << poles[0].transpose () << " / " << poles[1].transpose () << "\n";
  }
  return 0;
}

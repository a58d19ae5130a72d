/*
 * Example: learn a model's match constraints from labelled scans with ground-truth superquadrics.
 *   learn_model_constraints data/models/figurine.json data/scans/isolated_walking_view1.pcd [more scans ...]
 * Each scan X.pcd (x y z label, labels as pcl_sq_synth writes them: object 0, part p = p + 1) comes with its
 * ground-truth superquadrics X.gt.pcd (labels = the scan's). Shows: LearningExample from a labelled scan,
 * truthFromScannerLabels, ModelLearning and its report; prints the learned model as JSON.
 */
#include <pcl/superquadric/recognition/model_learning.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/io/pcd_io.h>

#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc < 3)
  {
    std::cerr << "usage: " << argv[0] << " model.json scan.pcd [scan.pcd ...]\n";
    return 1;
  }
  sq::ObjectModel model;
  std::string error;
  if (!sq::loadObjectModel (argv[1], model, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  std::vector<sq::LearningExample> examples;
  for (int i = 2; i < argc; ++i)
  {
    const std::string scan_path = argv[i];
    const std::string stem = scan_path.substr (0, scan_path.size () - 4); // without ".pcd"
    sq::LearningExample example;
    pcl::PointCloud<pcl::PointXYZL>::Ptr scan (new pcl::PointCloud<pcl::PointXYZL>);
    if (pcl::io::loadPCDFile (scan_path, *scan) < 0 || !sq::loadSuperquadricPCD (stem + ".gt.pcd", example.parts, error))
    {
      std::cerr << "cannot load " << scan_path << " and its .gt.pcd " << error << "\n";
      return 1;
    }
    // Ground-truth parts: the recovered labels are the scan's own, and so is the truth.
    std::vector<std::uint32_t> labels;
    for (const auto &p : *scan)
      labels.push_back (p.label);
    example.cloud = scan;
    example.truth = sq::truthFromScannerLabels (labels, 0, static_cast<int> (model.parts.size ()));
    example.name = scan_path;
    examples.push_back (example);
  }
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;          // margin 0.2, trim 0.05, no score margin, ...
  options.min_observations = 1;         // a demonstration on one or two scans; use >= 3 (the default) for real
  learning.setOptions (options);
  sq::ObjectModel learned;
  sq::LearningReport report;
  if (!learning.learn (examples, learned, report))
    return 1;
  std::cout << sq::toText (report) << sq::toJson (learned) << "\n";
  return 0;
}

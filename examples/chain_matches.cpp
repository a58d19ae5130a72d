/*
 * Example: chain matches (SearchOptions::chain_matches).
 *   chain_matches data/models/figurine.json data/scans/complex_scene02.gt.pcd data/scans/complex_scene02.pcd
 * Shows: a straight limb is one superquadric to a sensor, and a segmentation recovers it as one part. The example
 * takes a scan's ground-truth parts (label p + 1 for model part p of the first figurine) and labelled range points,
 * finds the straightest limb (parent and child across a flexible joint, both visible), gives the child's points the
 * parent's label and fits one superquadric to both, then recognises the figurine the paper's way and with chain
 * matches: the merged part is then matched to both model parts, each refitted to its side of the joint.
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

namespace sq = pcl::superquadric;

namespace
{
Eigen::Vector3d
mainAxis (const sq::Superquadric &q)
{
  return q.getRotation ().col (q.minimalInertiaAxisIndex ());
}
} // namespace

int
main (int argc, char **argv)
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " model.json gt_parts.pcd labelled_scan.pcd\n";
    return 1;
  }
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  pcl::PointCloud<pcl::PointXYZL> scan;
  if (!sq::loadObjectModel (argv[1], model, error) || !sq::loadSuperquadricPCD (argv[2], parts, error) ||
      pcl::io::loadPCDFile (argv[3], scan) < 0)
  {
    std::cerr << "cannot read the inputs " << error << "\n";
    return 1;
  }
  // Visible points per label.
  const auto points_of = [&scan] (std::uint32_t label) {
    std::size_t n = 0;
    for (const pcl::PointXYZL &p : scan)
      n += p.label == label && pcl::isFinite (p);
    return n;
  };
  const auto truth = [&parts] (std::uint32_t label) -> const sq::Superquadric * {
    for (const auto &p : parts)
      if (p.label == label)
        return &p.model;
    return nullptr;
  };
  // The straightest limb: a flexible joint whose two parts are both visible, main axes nearest parallel.
  int best = -1;
  double best_angle = std::numeric_limits<double>::infinity ();
  for (std::size_t k = 0; k < model.joints.size (); ++k)
  {
    const sq::Joint &joint = model.joints[k];
    const int parent = model.partIndex (joint.parent), child = model.partIndex (joint.child);
    if (joint.type != sq::JointType::FLEXIBLE || parent < 0 || child < 0 || parent == model.partIndex (model.central_part))
      continue;
    const auto *a = truth (static_cast<std::uint32_t> (parent + 1));
    const auto *b = truth (static_cast<std::uint32_t> (child + 1));
    if (!a || !b || points_of (static_cast<std::uint32_t> (parent + 1)) < 50 ||
        points_of (static_cast<std::uint32_t> (child + 1)) < 50)
      continue;
    const double angle = std::acos (std::min (1.0, std::abs (mainAxis (*a).dot (mainAxis (*b))))) * 180.0 / M_PI;
    if (angle < best_angle)
    {
      best_angle = angle;
      best = static_cast<int> (k);
    }
  }
  if (best < 0)
  {
    std::cerr << "the scan shows no limb with both parts\n";
    return 1;
  }
  const int parent = model.partIndex (model.joints[best].parent), child = model.partIndex (model.joints[best].child);
  const auto parent_label = static_cast<std::uint32_t> (parent + 1), child_label = static_cast<std::uint32_t> (child + 1);

  // The segmentation's view of it: one region, one superquadric.
  auto merged_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZL>> (scan);
  std::vector<Eigen::Vector3d> points;
  for (pcl::PointXYZL &p : *merged_cloud)
  {
    if (p.label == child_label)
      p.label = parent_label;
    if (p.label == parent_label && pcl::isFinite (p))
      points.push_back (p.getVector3fMap ().cast<double> ());
  }
  Eigen::Matrix3Xd region (3, static_cast<Eigen::Index> (points.size ()));
  for (std::size_t i = 0; i < points.size (); ++i)
    region.col (static_cast<Eigen::Index> (i)) = points[i];
  const sq::FitResult fit = sq::SuperquadricFitter ().fit (region);
  if (!fit.success)
  {
    std::cerr << "cannot fit the merged limb: " << fit.message << "\n";
    return 1;
  }
  std::vector<sq::SuperquadricPart> scene;
  for (const auto &p : parts)
    if (p.label != child_label)
    {
      scene.push_back (p);
      if (p.label == parent_label)
        scene.back ().model = fit.model;
    }
  const Eigen::Vector3d &a = fit.model.getSize ();
  std::printf ("merged '%s' and '%s' (main axes %.1f deg apart): one superquadric a = (%.1f, %.1f, %.1f), e = (%.2f, "
               "%.2f), %.1f long along its main axis\n",
               model.parts[parent].name.c_str (), model.parts[child].name.c_str (), best_angle, a[0], a[1], a[2],
               fit.model.getEpsilon1 (), fit.model.getEpsilon2 (),
               2.0 * a[fit.model.minimalInertiaAxisIndex ()]);

  const auto recognise = [&] (const char *what, bool chain) {
    sq::InterpretationTreeRecognition recognition;
    recognition.setObjectModels ({model});
    recognition.setSceneParts (scene);
    recognition.setInputCloud (merged_cloud);
    sq::SearchOptions options;
    options.chain_matches = chain;
    recognition.setSearchOptions (options);
    std::vector<sq::RecognitionHypothesis> detections;
    if (!recognition.recognize (detections))
      return false;
    for (const auto &h : detections)
    {
      // The model parts matched to the merged part (the figurine is left-right symmetric: maybe the mirror limb).
      std::string names;
      int count = 0;
      double worst = 0.0;
      for (std::size_t p = 0; p < h.matches.size (); ++p)
        if (h.matches[p].scene_label && *h.matches[p].scene_label == parent_label)
        {
          names += (count++ ? " and '" : "'") + h.matches[p].model_part + "'";
          // Distance of the refitted part to the nearer true part of the limb.
          const Eigen::Vector3d c = h.parts[p].getTranslation ();
          worst = std::max (worst, std::min ((c - truth (parent_label)->getTranslation ()).norm (),
                                             (c - truth (child_label)->getTranslation ()).norm ()));
        }
      if (count == 0)
        continue; // another object
      std::printf ("%s: %d real matches, score %.3f; the merged part is %s%s, refitted within %.1f of the true "
                   "parts\n",
                   what, h.real_matches, h.score, names.c_str (), count == 2 ? " (matched to both)" : "", worst);
      return true;
    }
    std::printf ("%s: no detection matches the merged limb\n", what);
    return true;
  };
  if (!recognise ("paper", false) || !recognise ("chain matches", true))
  {
    std::cerr << "recognition failed\n";
    return 1;
  }
  return 0;
}

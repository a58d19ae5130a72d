/*
 * Example: recognise a part the segmentation split in two, by grouping touching parts.
 *   part_grouping data/scans/isolated_walking_view1.gt.pcd data/scans/isolated_walking_view1.pcd 2
 * Shows: a labelled range image whose part 2 (the figurine's torso) is cut in two halves, each fitted on its own
 * as an over-segmentation would leave it; groupAdjacentParts (the touching parts one superquadric explains nearly
 * as well as their own models do); and InterpretationTreeRecognition of a one-part model of the whole torso
 * (makeSinglePartModel) without and with setPartGrouping. Without it the model can only take a half; with it,
 * the group of both halves, and the match lists both labels (PartMatch::scene_labels).
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/recognition/scene_part_grouping.h>

#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace sq = pcl::superquadric;

namespace
{
/** The segmenter's fit (SuperquadricFamily: fit, then the final fit seen from the sensor) of some points. */
bool
fitPart (const std::vector<Eigen::Vector3d> &points, const Eigen::Vector3d &view, std::uint32_t label,
         sq::SuperquadricPart &part)
{
  Eigen::Matrix3Xd m (3, static_cast<Eigen::Index> (points.size ()));
  for (std::size_t i = 0; i < points.size (); ++i)
    m.col (static_cast<Eigen::Index> (i)) = points[i];
  const sq::SuperquadricFamily family;
  const auto coarse = family.fit (m, nullptr);
  if (!coarse)
    return false;
  const auto model = family.refine (m, *coarse, view);
  double sum = 0.0;
  for (const Eigen::Vector3d &p : points)
    sum += std::pow (model->distance (p), 2);
  part = model->toPart ();
  part.label = label;
  part.support = static_cast<std::uint32_t> (points.size ());
  part.fit_error = static_cast<float> (std::sqrt (sum / static_cast<double> (points.size ())));
  return true;
}
} // namespace

int
main (int argc, char **argv)
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " parts.pcd labelled_scan.pcd label_to_split\n";
    return 1;
  }
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
  pcl::PointCloud<pcl::PointXYZL>::Ptr scan (new pcl::PointCloud<pcl::PointXYZL>);
  std::string error;
  if (!sq::loadSuperquadricPCD (argv[1], parts, error) || pcl::io::loadPCDFile (argv[2], *scan) < 0)
  {
    std::cerr << "cannot read the inputs " << error << "\n";
    return 1;
  }
  const auto split = static_cast<std::uint32_t> (std::stoul (argv[3]));
  std::uint32_t half = 0; // a new label for one half
  for (const auto &p : parts)
    half = std::max (half, p.label + 1);

  // Cut the part's points in two halves along its longest semi-axis, and fit each half.
  const auto at = std::find_if (parts.begin (), parts.end (), [&] (const auto &p) { return p.label == split; });
  if (at == parts.end ())
  {
    std::cerr << "no part " << split << "\n";
    return 1;
  }
  int longest = 0;
  at->model.getSize ().maxCoeff (&longest);
  const Eigen::Vector3d axis = at->model.getRotation ().col (longest);
  std::vector<double> along;
  for (const auto &p : *scan)
    if (p.label == split && std::isfinite (p.x))
      along.push_back (axis.dot (p.getVector3fMap ().cast<double> ()));
  if (along.size () < 20)
  {
    std::cerr << "part " << split << " has too few points\n";
    return 1;
  }
  std::nth_element (along.begin (), along.begin () + static_cast<std::ptrdiff_t> (along.size () / 2), along.end ());
  const double cut = along[along.size () / 2];
  std::vector<Eigen::Vector3d> pieces[2], all;
  for (auto &p : *scan)
    if (p.label == split && std::isfinite (p.x))
    {
      const Eigen::Vector3d point = p.getVector3fMap ().cast<double> ();
      const bool second = axis.dot (point) < cut;
      all.push_back (point);
      if (second)
        p.label = half;
      pieces[second].push_back (point);
    }
  const Eigen::Vector3d view = scan->sensor_origin_.head<3> ().cast<double> ();
  sq::SuperquadricPart first, second, joined;
  if (!fitPart (pieces[0], view, split, first) || !fitPart (pieces[1], view, half, second) ||
      !fitPart (all, view, split, joined))
    return 1;
  // The object to find: that part as the segmenter fits it whole (a one-part model, sizes within 25%).
  sq::SinglePartModelOptions single;
  single.units = "mm";
  single.size_margin = 0.25;
  if (!sq::makeSinglePartModel (joined.model, joined.fit_error, single, model, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  *at = first;
  parts.push_back (second);
  std::cout << "part " << split << " cut in two: " << split << " (" << pieces[0].size () << " points) and " << half
            << " (" << pieces[1].size () << ")\n";

  sq::PartGroupingOptions options; // one superquadric at most 1.5 times worse than the parts' own models
  std::vector<sq::ScenePartGroup> groups;
  if (!sq::groupAdjacentParts (*scan, parts, options, groups, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  std::cout << groups.size () << " part group(s)\n";
  for (const sq::ScenePartGroup &g : groups)
  {
    std::cout << "  group";
    for (const std::uint32_t label : g.members)
      std::cout << (label == g.members.front () ? " " : "+") << label;
    std::cout << ": RMS " << g.rms << " (the parts' own models: " << g.members_rms << "), semi-axes "
              << g.part.model.getSize ().transpose () << "\n";
  }

  // The recognition matches a group like any other scene part, never together with one of its members.
  for (const bool group : {false, true})
  {
    sq::InterpretationTreeRecognition recognition;
    recognition.setObjectModels ({model});
    recognition.setSceneParts (parts);
    recognition.setInputCloud (scan);
    recognition.setPartGrouping (group);
    recognition.setPartGroupingOptions (options);
    std::vector<sq::RecognitionHypothesis> detections;
    if (!recognition.recognize (detections))
      return 1;
    std::cout << (group ? "with" : "without") << " part grouping: " << detections.size () << " detection(s)";
    for (const auto &h : detections)
      for (const auto &m : h.matches)
        if (m.model_part == model.central_part)
        {
          std::cout << ", " << m.model_part << " matched to";
          for (const std::uint32_t label : m.scene_labels)
            std::cout << " " << label;
        }
    std::cout << "\n";
  }
  return 0;
}

/*
 * Example: depth anchoring of the configuration (VerificationOptions::anchor_depth).
 *   depth_anchoring data/models/figurine.json data/scans/isolated_walking_view1.gt.pcd \
 *                   data/scans/isolated_walking_view1.pcd
 * Shows: the right interpretation of a scan's figurine (its ground-truth parts, label p + 1 for model part p, and the
 * labelled range points) verified as it is, then with the torso's superquadric made twice as deep behind its
 * visible surface, as one-sided data allows: the paper's configuration from the scene superquadrics' centres, and
 * the configuration anchored on the torso's range points with the scan's sensor origin (its VIEWPOINT). The deep
 * torso fails the paper's configuration (the model is configured behind the figurine); anchored, it passes it and
 * goes on to the pose-only refit, which with Table 4's D_1 = 3 rejects this deformed torso either way (as scanned
 * too: the bundled scans have realistic, deformed parts).
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <cstdio>
#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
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
  // Regions: each part's labelled points; the assignment: model part p -> the scene part labelled p + 1.
  std::vector<Eigen::Matrix3Xd> regions (parts.size ());
  std::vector<int> assignment (model.parts.size (), -1);
  for (std::size_t s = 0; s < parts.size (); ++s)
  {
    std::vector<Eigen::Vector3d> points;
    for (const pcl::PointXYZL &p : scan)
      if (p.label == parts[s].label && pcl::isFinite (p))
        points.push_back (p.getVector3fMap ().cast<double> ());
    regions[s].resize (3, static_cast<Eigen::Index> (points.size ()));
    for (std::size_t i = 0; i < points.size (); ++i)
      regions[s].col (static_cast<Eigen::Index> (i)) = points[i];
    if (parts[s].label >= 1 && parts[s].label <= model.parts.size () && points.size () >= 50)
      assignment[parts[s].label - 1] = static_cast<int> (s);
  }
  const int torso = model.partIndex (model.central_part);
  if (torso < 0 || assignment[torso] < 0)
  {
    std::cerr << "the scan shows no torso\n";
    return 1;
  }
  const Eigen::Vector3d origin = scan.sensor_origin_.head<3> ().cast<double> ();
  auto verify = [&] (const char *what, const std::vector<sq::SuperquadricPart> &scene, bool anchored) {
    sq::VerificationOptions options;
    options.anchor_depth = anchored;
    sq::InterpretationVerifier verifier;
    verifier.setModel (model);
    verifier.setSceneParts (scene);
    verifier.setRegions (regions);
    verifier.setOptions (options);
    verifier.setSensorOrigin (origin);
    const sq::VerificationResult r = verifier.verify (assignment);
    const Eigen::Vector3d c = verifier.sceneCentre (torso, assignment[torso]);
    std::printf ("%s: %s%s%s; torso centre used (%.1f, %.1f, %.1f)\n", what, sq::toString (r.stage),
                 r.accepted () ? "" : ": ", r.reason.c_str (), c.x (), c.y (), c.z ());
  };
  verify ("as scanned, paper", parts, false);
  verify ("as scanned, anchored", parts, true);
  // Twice as deep along the semi-axis nearest the line of sight, the visible surface kept.
  std::vector<sq::SuperquadricPart> deep = parts;
  sq::Superquadric &q = deep[assignment[torso]].model;
  const Eigen::Vector3d ray = (q.getTranslation () - origin).normalized ();
  int k = 0;
  (q.getRotation ().transpose () * ray).cwiseAbs ().maxCoeff (&k);
  Eigen::Vector3d size = q.getSize ();
  const double extra = size[k];
  size[k] += extra;
  q.setSize (size);
  q.setTranslation (q.getTranslation () + extra * ray);
  verify ("torso twice as deep, paper", deep, false);
  verify ("torso twice as deep, anchored", deep, true);
  return 0;
}

/*
 * Example: folded wildcards (VerificationOptions::reject_folded_wildcards).
 *   folded_wildcards data/models/figurine.json data/scans/isolated_walking_view1.gt.pcd
 * Shows: Eq. 3 configures a wildcard whose child is matched along the line from its joint towards that child. The
 * example takes a scan's ground-truth parts (label p + 1 for model part p), makes each thigh in turn a wildcard
 * and gives its shank the head's part instead (the misread the check exists for: a head taken for a shank below a
 * missed thigh), and checks the structure of that interpretation and of the correct one with the thigh a wildcard,
 * with the check off (the default) and on.
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <iostream>
#include <string>
#include <vector>

namespace sq = pcl::superquadric;

int
main (int argc, char **argv)
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " model.json gt_parts.pcd\n";
    return 1;
  }
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  if (!sq::loadObjectModel (argv[1], model, error) || !sq::loadSuperquadricPCD (argv[2], parts, error))
  {
    std::cerr << "cannot read the inputs: " << error << "\n";
    return 1;
  }
  // The correct interpretation: model part p is the scene part labelled p + 1 where there is one.
  std::vector<int> truth (model.parts.size (), -1);
  for (std::size_t i = 0; i < parts.size (); ++i)
    if (parts[i].label >= 1 && parts[i].label <= model.parts.size ())
      truth[parts[i].label - 1] = static_cast<int> (i);
  const int head = model.partIndex ("head");
  if (head < 0 || truth[head] < 0 || truth[model.partIndex (model.central_part)] < 0)
  {
    std::cerr << "the scan's ground truth has no head or no central part\n";
    return 1;
  }
  sq::InterpretationVerifier verifier;
  verifier.setModel (model);
  verifier.setSceneParts (parts);
  sq::VerificationOptions off, on;
  on.reject_folded_wildcards = true;
  const auto judge = [&] (const std::vector<int> &assignment) {
    std::string out;
    for (const auto *options : {&off, &on})
    {
      verifier.setOptions (*options);
      const sq::VerificationResult r = verifier.checkStructure (assignment);
      out += std::string (options == &off ? "off: " : ", on: ") + sq::toString (r.stage);
      if (!r.accepted () && options == &on)
        out += " (" + r.reason + ")";
    }
    return out;
  };
  for (const std::string side : {"1", "2"})
  {
    const int thigh = model.partIndex ("thigh_" + side), shank = model.partIndex ("shank_" + side);
    if (thigh < 0 || shank < 0)
      continue;
    std::vector<int> correct = truth;
    correct[thigh] = -1;
    std::vector<int> misread = correct;
    misread[shank] = truth[head];
    misread[head] = -1;
    std::cout << "thigh_" << side << " a wildcard, shank_" << side << " its own part: " << judge (correct) << "\n"
              << "thigh_" << side << " a wildcard, shank_" << side << " the head's part: " << judge (misread) << "\n";
  }
  return 0;
}

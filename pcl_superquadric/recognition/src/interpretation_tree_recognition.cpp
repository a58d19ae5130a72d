/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/support_plane.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Range points per scene part (index-aligned), from the labelled cloud. */
std::vector<Eigen::Matrix3Xd>
regionsFromCloud (const pcl::PointCloud<pcl::PointXYZL> &cloud, const std::vector<SuperquadricPart> &scene,
                  Eigen::Index min_points)
{
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < scene.size (); ++i)
    index.emplace (scene[i].label, i);
  std::vector<Eigen::Index> counts (scene.size (), 0);
  std::size_t unknown = 0;
  for (const auto &p : cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z) || p.label == 0)
      continue;
    const auto it = index.find (p.label);
    if (it == index.end ())
      ++unknown;
    else
      ++counts[it->second];
  }
  std::vector<Eigen::Matrix3Xd> regions (scene.size ());
  for (std::size_t i = 0; i < scene.size (); ++i)
    regions[i].resize (3, counts[i]);
  std::vector<Eigen::Index> filled (scene.size (), 0);
  for (const auto &p : cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z) || p.label == 0)
      continue;
    const auto it = index.find (p.label);
    if (it != index.end ())
      regions[it->second].col (filled[it->second]++) = Eigen::Vector3d (p.x, p.y, p.z);
  }
  if (unknown > 0)
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition] %zu labelled points have labels of no scene "
              "part (ignored)\n",
              unknown);
  std::size_t empty = 0;
  for (std::size_t i = 0; i < scene.size (); ++i)
    empty += counts[i] < min_points && scene[i].type == PartModelType::SUPERQUADRIC;
  if (empty > 0)
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition] %zu scene parts have fewer than %lld points in "
              "the labelled cloud (they cannot be verified and are not matched)\n",
              empty, static_cast<long long> (min_points));
  return regions;
}
} // namespace

void
InterpretationTreeRecognition::appendPartGroups (std::vector<SuperquadricPart> &scene,
                                                 std::vector<std::vector<int>> &members,
                                                 std::vector<Eigen::Matrix3Xd> &regions)
{
  if (!cloud_ || !cloud_->isOrganized ())
  {
    if (group_parts_asked_)
      PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] part grouping needs the organized "
                "labelled range image (setInputCloud): no groups\n");
    return;
  }
  std::string error;
  std::vector<ScenePartGroup> groups;
  if (!groupAdjacentParts (*cloud_, scene_, grouping_options_, groups, error))
  {
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] no part groups: %s\n", error.c_str ());
    return;
  }
  std::uint32_t top = 0;
  std::map<std::uint32_t, int> index;
  for (std::size_t i = 0; i < scene_.size (); ++i)
  {
    top = std::max (top, scene_[i].label);
    index.emplace (scene_[i].label, static_cast<int> (i));
  }
  if (groups.size () >= std::numeric_limits<std::uint32_t>::max () - top)
  {
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] no part groups: the scene's labels "
              "leave no room for group labels\n");
    return;
  }
  for (ScenePartGroup &group : groups)
  {
    group.part.label = ++top;
    // The region: the members' points (regions, index-aligned with the scene, come from the same cloud).
    std::vector<int> covered;
    Eigen::Index points = 0;
    for (const std::uint32_t label : group.members)
    {
      covered.push_back (index.at (label));
      points += regions[covered.back ()].cols ();
    }
    Eigen::Matrix3Xd region (3, points);
    Eigen::Index filled = 0;
    for (const int j : covered)
    {
      region.middleCols (filled, regions[j].cols ()) = regions[j];
      filled += regions[j].cols ();
    }
    regions.push_back (std::move (region));
    scene.push_back (group.part);
    members.push_back (std::move (covered));
    groups_.push_back (std::move (group));
  }
}

bool
InterpretationTreeRecognition::recognize (std::vector<RecognitionHypothesis> &hypotheses)
{
  hypotheses.clear ();
  groups_.clear ();
  nodes_ = verifications_ = 0;
  if (models_.empty ())
  {
    PCL_ERROR ("[pcl::superquadric::InterpretationTreeRecognition::recognize] no object models set\n");
    return false;
  }
  const VerificationOptions &v = verification_options_;
  if (!(v.max_free_space_fraction >= 0.0) || !(v.max_object_free_space_fraction >= 0.0) ||
      !(v.max_unseen_free_space_fraction >= 0.0) ||
      !(v.free_space_margin_factor >= 0.0) || (v.score_margin && !(*v.score_margin >= 0.0 && *v.score_margin <= 1.0)) ||
      !std::isfinite (v.free_space_margin_factor) || v.free_space_samples < 0 || v.min_free_space_samples < 0 ||
      (v.open_joint_samples && *v.open_joint_samples < 0) ||
      (v.max_up_angle && !(*v.max_up_angle >= 0.0 && *v.max_up_angle <= M_PI)))
  {
    PCL_ERROR ("[pcl::superquadric::InterpretationTreeRecognition::recognize] invalid verification options (free-space "
               "fractions and margin factor must be numbers >= 0, sample counts >= 0, the score margin in [0, 1], the "
               "up-axis angle in [0, pi])\n");
    return false;
  }
  for (const ObjectModel &model : models_)
  {
    // Models built in code get the file loader's full validation (parts, joint tree, search order, constraints).
    ObjectModel checked;
    std::string error;
    if (!parseObjectModel (toJson (model), checked, error))
    {
      PCL_ERROR ("[pcl::superquadric::InterpretationTreeRecognition::recognize] model '%s' is not valid: %s\n",
                 model.name.c_str (), error.c_str ());
      return false;
    }
  }
  std::set<std::uint32_t> labels;
  std::size_t usable = 0;
  for (const SuperquadricPart &part : scene_)
  {
    if (!labels.insert (part.label).second)
    {
      PCL_ERROR ("[pcl::superquadric::InterpretationTreeRecognition::recognize] scene label %u is used by more "
                 "than one part\n",
                 part.label);
      return false;
    }
    usable += part.type == PartModelType::SUPERQUADRIC && part.model.isValid ();
  }
  if (usable < scene_.size ())
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] %zu of %zu scene parts are planes or "
              "not valid superquadrics (not matched)\n",
              scene_.size () - usable, scene_.size ());
  if (usable == 0)
  {
    PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] the scene has no usable "
              "superquadric parts: nothing to recognise\n");
    return true;
  }

  // The plane the objects rest on, for models with an up axis: the caller's, else the scene's largest plane.
  used_support_normal_ = support_normal_;
  if (!used_support_normal_ && std::any_of (models_.begin (), models_.end (), [] (const ObjectModel &model) {
        return model.verification.up_axis.has_value ();
      }))
  {
    if (SupportPlane plane; findSupportPlane (scene_, plane))
      used_support_normal_ = plane.normal;
    else
      PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] no support plane in the scene (no "
                "plane part with 20%% of the points): the models' up axes are not checked\n");
  }

  std::vector<Eigen::Matrix3Xd> regions;
  std::shared_ptr<FreeSpaceCheck> free_space;
  if (cloud_)
  {
    regions = regionsFromCloud (*cloud_, scene_, verification_options_.min_region_points);
    // Free space needs one viewpoint: an organized cloud (a range image); an unorganized one may merge views.
    if (verification_options_.judgesFreeSpace () && cloud_->isOrganized ())
    {
      free_space = std::make_shared<FreeSpaceCheck> ();
      std::string error;
      if (!free_space->setObservation (*cloud_, error))
      {
        PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] no free-space check: %s\n",
                  error.c_str ());
        free_space.reset ();
      }
    }
  }

  // The scene the searches match: the single parts, then the groups of parts (each with a label above every scene
  // label); members[i]: the single parts scene part i covers.
  std::vector<SuperquadricPart> scene = scene_;
  std::vector<std::vector<int>> members (scene_.size ());
  for (std::size_t i = 0; i < scene_.size (); ++i)
    members[i] = {static_cast<int> (i)};
  if (group_parts_)
    appendPartGroups (scene, members, regions);

  const std::size_t m = models_.size ();
  std::vector<std::unique_ptr<InterpretationVerifier>> verifiers;
  std::vector<std::unique_ptr<InterpretationTreeSearch>> searches;
  for (const ObjectModel &model : models_)
  {
    auto verifier = std::make_unique<InterpretationVerifier> ();
    verifier->setModel (model);
    verifier->setSceneParts (scene);
    verifier->setRegions (regions);
    verifier->setOptions (verification_options_);
    verifier->setFreeSpaceCheck (free_space);
    if (used_support_normal_)
      verifier->setSupportNormal (*used_support_normal_);
    auto search = std::make_unique<InterpretationTreeSearch> ();
    search->setModel (model);
    search->setSceneParts (scene);
    search->setPartMembers (members);
    search->setVerifier (verifier.get ());
    search->setOptions (search_options_);
    search->setTraceCallback (trace_, trace_inconsistent_);
    verifiers.push_back (std::move (verifier));
    searches.push_back (std::move (search));
  }

  // With a range image, a part with too few points can never pass the refit: it is not matched at all (the
  // wildcard stands in for it), which keeps the search from verifying interpretations bound to fail.
  std::vector<bool> excluded (scene.size (), false);
  if (!regions.empty ())
    for (std::size_t i = 0; i < scene.size (); ++i)
      excluded[i] = regions[i].cols () < verification_options_.min_region_points;
  // covering[j]: the scene parts (single or groups) that cover single part j.
  std::vector<std::vector<std::size_t>> covering (scene_.size ());
  for (std::size_t i = 0; i < scene.size (); ++i)
    for (const int j : members[i])
      covering[j].push_back (i);
  std::vector<std::optional<SearchResult>> cached (m);
  while (static_cast<int> (hypotheses.size ()) < max_detections_)
  {
    int best = -1;
    for (std::size_t k = 0; k < m; ++k)
    {
      if (!cached[k])
      {
        cached[k] = searches[k]->search (excluded);
        nodes_ += cached[k]->nodes;
        verifications_ += cached[k]->verifications;
        if (cached[k]->truncated)
          PCL_WARN ("[pcl::superquadric::InterpretationTreeRecognition::recognize] search for '%s' stopped at its "
                    "limit (%llu nodes, %llu verifications): the result may not be the best\n",
                    models_[k].name.c_str (), static_cast<unsigned long long> (cached[k]->nodes),
                    static_cast<unsigned long long> (cached[k]->verifications));
      }
      if (cached[k]->found &&
          (best < 0 || cached[k]->verification.score > cached[best]->verification.score + 1e-12))
        best = static_cast<int> (k);
    }
    if (best < 0)
      break;
    const SearchResult &r = *cached[best];
    const ObjectModel &model = models_[best];
    RecognitionHypothesis h;
    h.model_name = model.name;
    h.model_index = best;
    h.score = r.verification.score;
    h.real_matches = r.verification.real_matches;
    h.pose = r.verification.pose.matrix ();
    h.parts = r.verification.refitted;
    h.part_errors = r.verification.part_error;
    h.part_free_space = r.verification.part_free_space;
    h.free_space = r.verification.free_space;
    h.up_angle = r.verification.up_angle;
    for (std::size_t i = 0; i < model.parts.size (); ++i)
    {
      PartMatch match;
      match.model_part = model.parts[i].name;
      if (r.assignment[i] >= 0)
      {
        for (const int j : members[r.assignment[i]])
        {
          match.scene_labels.push_back (scene_[j].label);
          for (const std::size_t k : covering[j])
            excluded[k] = true;
        }
        std::sort (match.scene_labels.begin (), match.scene_labels.end ());
        match.scene_label = match.scene_labels.front ();
      }
      h.matches.push_back (match);
    }
    hypotheses.push_back (std::move (h));
    // Searches whose best interpretation used a part now taken must run again; the others stay the best
    // (taking parts away cannot create a better interpretation).
    for (std::size_t k = 0; k < m; ++k)
    {
      if (!cached[k] || !cached[k]->found)
        continue;
      for (const int s : cached[k]->assignment)
        if (s >= 0 && excluded[s])
        {
          cached[k].reset ();
          break;
        }
    }
  }
  return true;
}

} // namespace superquadric
} // namespace pcl

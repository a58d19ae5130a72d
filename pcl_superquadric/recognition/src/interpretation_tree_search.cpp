/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/interpretation_tree_search.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace superquadric
{
const char *
toString (SearchEvent event)
{
  switch (event)
  {
  case SearchEvent::INCONSISTENT: return "inconsistent";
  case SearchEvent::PRUNED_STRUCTURE: return "pruned_structure";
  case SearchEvent::REJECTED: return "rejected";
  case SearchEvent::VERIFIED: return "verified";
  case SearchEvent::NOT_BETTER: return "not_better";
  case SearchEvent::TRUNCATED: return "truncated";
  }
  return "unknown";
}

struct InterpretationTreeSearch::State
{
  std::vector<std::vector<int>> candidates; // per level: unary-consistent scene parts
  std::vector<int> remaining;               // per level: levels >= it with any candidate
  std::vector<int> level_scene;             // per level: the matched scene part or -1
  std::vector<int> assignment;              // per model part: the matched scene part or -1
  std::vector<bool> used; // per single scene part
  const std::vector<bool> *excluded {nullptr};
  SearchResult result;
  double best_score {-std::numeric_limits<double>::infinity ()};
  int min_real {1};
  bool stop {false};
  bool tracing {false};
};

void
InterpretationTreeSearch::setModel (const ObjectModel &model)
{
  model_ = model;
  const std::size_t n = model_.parts.size ();
  level_part_.clear ();
  central_ = model_.partIndex (model_.central_part);
  for (const std::string &name : model_.search_order)
    level_part_.push_back (model_.partIndex (name));
  model_descriptors_.clear ();
  for (const ModelPart &part : model_.parts)
    model_descriptors_.push_back (inertiaOrderedDescriptor (part));

  level_distances_.assign (level_part_.size (), {});
  for (std::size_t level = 0; level < level_part_.size (); ++level)
  {
    const auto c = model_.constraints.find (model_.search_order[level]);
    if (c == model_.constraints.end ())
      continue;
    for (const DistanceConstraint &d : c->second.distances)
    {
      const auto other = std::find (model_.search_order.begin (), model_.search_order.end (), d.other);
      const int other_level = static_cast<int> (other - model_.search_order.begin ());
      if (other_level < static_cast<int> (level))
        level_distances_[level].push_back ({other_level, d});
    }
  }
  // Object-size bound: the joint-chain length between two part centres (|r_ij| + |r_ji| per joint on the
  // path) plus both parts' largest semi-axes.
  std::vector<int> parent (n, -1);
  std::vector<double> link (n, 0.0);
  for (const Joint &joint : model_.joints)
  {
    const int p = model_.partIndex (joint.parent);
    const int c = model_.partIndex (joint.child);
    if (p >= 0 && c >= 0)
    {
      parent[c] = p;
      link[c] = joint.parent_offset.norm () + joint.child_offset.norm ();
    }
  }
  pair_bound_.assign (n, std::vector<double> (n, 0.0));
  for (std::size_t i = 0; i < n; ++i)
  {
    // Distance along the tree from i to each of its ancestors.
    std::vector<double> up (n, -1.0);
    double acc = 0.0;
    for (int a = static_cast<int> (i), guard = 0; a >= 0 && guard <= static_cast<int> (n); a = parent[a], ++guard)
    {
      up[a] = acc;
      acc += link[a];
    }
    for (std::size_t j = 0; j < n; ++j)
    {
      double acc_j = 0.0;
      int b = static_cast<int> (j);
      for (int guard = 0; b >= 0 && up[b] < 0.0 && guard <= static_cast<int> (n); ++guard)
      {
        acc_j += link[b];
        b = parent[b];
      }
      const double path = b >= 0 && up[b] >= 0.0 ? up[b] + acc_j : std::numeric_limits<double>::infinity ();
      pair_bound_[i][j] = path + model_.parts[i].size.maxCoeff () + model_.parts[j].size.maxCoeff ();
    }
  }
}

void
InterpretationTreeSearch::setSceneParts (const std::vector<SuperquadricPart> &parts)
{
  scene_ = parts;
  features_.clear ();
  centres_.clear ();
  volumes_.clear ();
  matchable_.clear ();
  for (const SuperquadricPart &part : parts)
  {
    const bool ok = part.type == PartModelType::SUPERQUADRIC && part.model.isValid ();
    matchable_.push_back (ok);
    ScenePartFeatures f;
    if (ok)
    {
      f.descriptor = inertiaOrderedDescriptor (part.model);
      f.volume = part.model.volume ();
    }
    features_.push_back (f);
    centres_.push_back (ok ? part.model.getTranslation () : Eigen::Vector3d::Zero ());
    volumes_.push_back (ok ? f.volume : 0.0);
  }
  members_.assign (parts.size (), {});
  for (std::size_t s = 0; s < parts.size (); ++s)
    members_[s] = {static_cast<int> (s)};
  volume_usable_ = matchable_;
}

bool
InterpretationTreeSearch::setPartMembers (const std::vector<std::vector<int>> &members)
{
  const int n = static_cast<int> (scene_.size ());
  bool ok = static_cast<int> (members.size ()) == n;
  for (std::size_t s = 0; ok && s < members.size (); ++s)
  {
    ok = !members[s].empty ();
    for (const int m : members[s])
      ok = ok && m >= 0 && m < n;
  }
  if (!ok)
  {
    PCL_ERROR ("[pcl::superquadric::InterpretationTreeSearch::setPartMembers] %zu member lists for %d scene parts, "
               "or an empty list or an index out of range\n",
               members.size (), n);
    return false;
  }
  members_ = members;
  for (std::size_t s = 0; s < members_.size (); ++s)
    volume_usable_[s] = matchable_[s] && isSingle (static_cast<int> (s));
  return true;
}

bool
InterpretationTreeSearch::isFree (const std::vector<bool> &used, int s) const
{
  for (const int m : members_[s])
    if (used[m])
      return false;
  return true;
}

void
InterpretationTreeSearch::setUsed (std::vector<bool> &used, int s, bool value) const
{
  for (const int m : members_[s])
    used[m] = value;
}

bool
InterpretationTreeSearch::isSingle (int s) const
{
  return members_[s].size () == 1 && members_[s][0] == s;
}

double
InterpretationTreeSearch::extendedVolumeOf (std::size_t s, double distance, int &neighbours) const
{
  // Single parts only, and not a group's own members.
  if (isSingle (static_cast<int> (s)))
    return extendedVolume (centres_, volumes_, s, distance, volume_usable_, neighbours);
  std::vector<bool> usable = volume_usable_;
  for (const int m : members_[s])
    usable[m] = false;
  return extendedVolume (centres_, volumes_, s, distance, usable, neighbours);
}

void
InterpretationTreeSearch::emit (State &state, SearchEvent event, const std::string &reason,
                                VerificationStage stage, double score) const
{
  if (!trace_)
    return;
  SearchTraceEntry entry;
  entry.model = model_.name;
  entry.event = event;
  for (const int s : state.level_scene)
    entry.labels.push_back (s >= 0 ? static_cast<std::int64_t> (scene_[s].label) : -1);
  entry.stage = stage;
  entry.reason = reason;
  entry.score = score;
  trace_ (entry);
}

SearchResult
InterpretationTreeSearch::search (const std::vector<bool> &excluded) const
{
  State state;
  state.excluded = &excluded;
  state.tracing = static_cast<bool> (trace_);
  state.min_real = std::max (1, model_.verification.min_real_matches);
  const std::size_t levels = level_part_.size ();
  const std::size_t n = scene_.size ();
  state.used.assign (n, false);
  state.candidates.assign (levels, {});
  for (std::size_t level = 0; level < levels; ++level)
  {
    const int part = level_part_[level];
    const PartConstraints &constraints = constraintsOf (part);
    std::vector<std::pair<double, int>> list;
    for (std::size_t s = 0; s < n; ++s)
    {
      if (!matchable_[s] || (!excluded.empty () && excluded[s]))
        continue;
      int neighbours = 0;
      double sum = 0.0;
      if (constraints.extended_volume)
        sum = extendedVolumeOf (s, constraints.extended_distance, neighbours);
      if (!checkUnaryConstraints (constraints, features_[s], sum, neighbours, false).ok ())
        continue;
      const double key =
          options_.best_first ? partDissimilarity (model_descriptors_[part], features_[s].descriptor) : 0.0;
      list.emplace_back (key, static_cast<int> (s));
    }
    std::stable_sort (list.begin (), list.end ());
    for (const auto &entry : list)
      state.candidates[level].push_back (entry.second);
  }
  state.remaining.assign (levels + 1, 0);
  for (std::size_t level = levels; level-- > 0;)
    state.remaining[level] = state.remaining[level + 1] + (state.candidates[level].empty () ? 0 : 1);
  state.result.assignment.assign (model_.parts.size (), -1);
  state.assignment.assign (model_.parts.size (), -1);
  expand (state, 0, 0);
  return state.result;
}

const PartConstraints &
InterpretationTreeSearch::constraintsOf (int part) const
{
  const auto c = model_.constraints.find (model_.parts[part].name);
  return c != model_.constraints.end () ? c->second : no_constraints_;
}

void
InterpretationTreeSearch::expand (State &state, std::size_t level, int real) const
{
  if (state.stop)
    return;
  if (++state.result.nodes > options_.max_nodes)
  {
    state.result.truncated = true;
    state.stop = true;
    emit (state, SearchEvent::TRUNCATED, "node limit reached", VerificationStage::ACCEPTED, 0.0);
    return;
  }
  if (level == level_part_.size ())
  {
    leaf (state, real);
    return;
  }
  const int part = level_part_[level];
  const double bound_if_matched = real + 1 + state.remaining[level + 1];
  const double bound_if_wildcard = real + state.remaining[level + 1];
  const auto can_beat = [&state] (double bound) { return bound > state.best_score && bound >= state.min_real; };

  // Candidates at this level: consistent with the binary constraints and the object-size bound.
  struct Entry
  {
    double key;
    int scene;
    ConstraintCheck check;
  };
  std::vector<Entry> entries;
  const bool explain = state.tracing && trace_inconsistent_;
  const auto binary = [&] (int s, double &misfit) -> ConstraintCheck {
    misfit = 0.0;
    for (const LevelDistance &ld : level_distances_[level])
    {
      const int other = state.level_scene[ld.level];
      if (other < 0)
        continue;
      const double d = (centres_[s] - centres_[other]).norm ();
      ConstraintCheck check = checkDistanceConstraint (ld.constraint, d, explain);
      if (!check.ok ())
        return check;
      const double half = 0.5 * (ld.constraint.distance.max - ld.constraint.distance.min);
      if (half > 0.0)
        misfit += std::abs (d - 0.5 * (ld.constraint.distance.max + ld.constraint.distance.min)) / half;
    }
    if (options_.bound_by_object_size)
      for (std::size_t l = 0; l < level; ++l)
      {
        const int other = state.level_scene[l];
        if (other < 0)
          continue;
        const double d = (centres_[s] - centres_[other]).norm ();
        const double bound = pair_bound_[part][level_part_[l]];
        if (d > bound)
        {
          ConstraintCheck check;
          check.failure = ConstraintFailure::EXTENT;
          if (explain)
            check.reason = "farther than the object's size allows from '" + model_.parts[level_part_[l]].name +
                           "' (" + std::to_string (d) + " > " + std::to_string (bound) + ")";
          return check;
        }
      }
    return {};
  };

  if (explain)
  {
    // Every scene part, so that the trace shows why each one was not expanded.
    const PartConstraints &constraints = constraintsOf (part);
    const auto &candidates = state.candidates[level];
    for (std::size_t s = 0; s < scene_.size (); ++s)
    {
      if (!isFree (state.used, static_cast<int> (s)) || !matchable_[s] ||
          (!state.excluded->empty () && (*state.excluded)[s]))
        continue;
      Entry entry {0.0, static_cast<int> (s), {}};
      const auto at = std::find (candidates.begin (), candidates.end (), static_cast<int> (s));
      if (at == candidates.end ())
      {
        int neighbours = 0;
        double sum = 0.0;
        if (constraints.extended_volume)
          sum = extendedVolumeOf (s, constraints.extended_distance, neighbours);
        entry.check = checkUnaryConstraints (constraints, features_[s], sum, neighbours, true);
        entry.key = options_.best_first ? -1.0 : static_cast<double> (s);
      }
      else
      {
        double misfit = 0.0;
        entry.check = binary (static_cast<int> (s), misfit);
        entry.key = !entry.check.ok () ? (options_.best_first ? -1.0 : static_cast<double> (s))
                    : (options_.best_first
                           ? partDissimilarity (model_descriptors_[part], features_[s].descriptor) + misfit
                           : static_cast<double> (s));
      }
      entries.push_back (entry);
    }
  }
  else
  {
    const auto &candidates = state.candidates[level];
    for (std::size_t rank = 0; rank < candidates.size (); ++rank)
    {
      const int s = candidates[rank];
      if (!isFree (state.used, s))
        continue;
      double misfit = 0.0;
      if (!binary (s, misfit).ok ())
        continue;
      // Best first: unary dissimilarity plus the normalised misfit of the distance constraints; otherwise the
      // scene order (the candidates are in scene order then).
      const double key = options_.best_first
                             ? partDissimilarity (model_descriptors_[part], features_[s].descriptor) + misfit
                             : static_cast<double> (rank);
      entries.push_back ({key, s, {}});
    }
  }
  std::stable_sort (entries.begin (), entries.end (), [] (const Entry &a, const Entry &b) {
    return a.key < b.key || (a.key == b.key && a.scene < b.scene);
  });
  // Match scene part s at this level, check the structure so far (interleaved verification), go deeper.
  const auto descend = [&] (int s) {
    state.level_scene.push_back (s);
    state.assignment[part] = s;
    bool sound = true;
    if (options_.interleave_verification && options_.verify && verifier_ && central_ >= 0 &&
        state.assignment[central_] >= 0 && level + 1 < level_part_.size ())
    {
      const VerificationResult structure = verifier_->checkStructure (state.assignment);
      if (!structure.accepted ())
      {
        sound = false;
        emit (state, SearchEvent::PRUNED_STRUCTURE, structure.reason, structure.stage, 0.0);
      }
    }
    if (sound)
      expand (state, level + 1, real + 1);
    state.assignment[part] = -1;
    state.level_scene.pop_back ();
  };

  for (const Entry &entry : entries)
  {
    if (!entry.check.ok ())
    {
      state.level_scene.push_back (entry.scene);
      emit (state, SearchEvent::INCONSISTENT, entry.check.reason, VerificationStage::ACCEPTED, 0.0);
      state.level_scene.pop_back ();
      continue;
    }
    if (!can_beat (bound_if_matched))
      break;
    setUsed (state.used, entry.scene, true);
    descend (entry.scene);
    setUsed (state.used, entry.scene, false);
    if (state.stop)
      return;
  }
  // A wildcard for the central part can never be verified (the object pose cannot be configured).
  if (can_beat (bound_if_wildcard) && part != central_)
  {
    state.level_scene.push_back (-1);
    expand (state, level + 1, real);
    state.level_scene.pop_back ();
  }
}

void
InterpretationTreeSearch::leaf (State &state, int real) const
{
  if (real < state.min_real)
    return;
  if (++state.result.verifications > options_.max_verifications)
  {
    state.result.truncated = true;
    state.stop = true;
    emit (state, SearchEvent::TRUNCATED, "verification limit reached", VerificationStage::ACCEPTED, 0.0);
    return;
  }
  std::vector<int> assignment (model_.parts.size (), -1);
  for (std::size_t level = 0; level < level_part_.size (); ++level)
    assignment[level_part_[level]] = state.level_scene[level];
  VerificationResult verification;
  if (options_.verify && verifier_)
    verification = verifier_->verify (assignment);
  else
  {
    verification.real_matches = real;
    verification.score = real;
  }
  if (!verification.accepted ())
  {
    emit (state, SearchEvent::REJECTED, verification.reason, verification.stage, 0.0);
    return;
  }
  if (verification.score > state.best_score + 1e-12)
  {
    state.best_score = verification.score;
    state.result.found = true;
    state.result.assignment = assignment;
    state.result.verification = std::move (verification);
    emit (state, SearchEvent::VERIFIED, "", VerificationStage::ACCEPTED, state.best_score);
  }
  else
    emit (state, SearchEvent::NOT_BETTER, "", VerificationStage::ACCEPTED, verification.score);
}

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief What happened at a point of the interpretation-tree search (for the search trace). */
enum class SearchEvent
{
  INCONSISTENT, ///< a match (model part, scene part) failed a constraint; the search does not go deeper
  PRUNED_STRUCTURE, ///< a partial interpretation failed the structural verification (interleaved verification)
  REJECTED,     ///< a consistent interpretation (a leaf) failed verification
  VERIFIED,     ///< a consistent interpretation passed verification and is the best so far
  NOT_BETTER,   ///< a consistent interpretation passed verification but does not beat the best one
  TRUNCATED     ///< the search stopped at the node or verification limit
};

/** \brief Short name of an event ("inconsistent", "rejected", ...). */
const char *
toString (SearchEvent event);

/** \brief One entry of the search trace. */
struct SearchTraceEntry
{
  /** \brief Name of the model searched. */
  std::string model;
  SearchEvent event {SearchEvent::REJECTED};
  /** \brief Scene labels matched so far, one per level in the model's search order: -1 is the wildcard. For
    * INCONSISTENT the last entry is the rejected candidate. */
  std::vector<std::int64_t> labels;
  /** \brief Verification stage (REJECTED, VERIFIED, NOT_BETTER). */
  VerificationStage stage {VerificationStage::ACCEPTED};
  /** \brief Why (the failed constraint or verification step). */
  std::string reason;
  /** \brief Score of a verified interpretation. */
  double score {0.0};
};

/** \brief Receives every trace entry, in search order. */
using SearchTraceCallback = std::function<void (const SearchTraceEntry &)>;

/** \brief Options of the search; the defaults are the improvements beyond the paper, paperAlgorithm() is the paper's
  * Algorithm 1 (docs/recognition.md#matching-and-search). */
struct SearchOptions
{
  /** \brief Best-first: at every level try the consistent scene parts in order of increasing dissimilarity to the
    * model part (plus the normalised misfit of the distance constraints); false = scene order, as the paper.
    * Default true. */
  bool best_first {true};
  /** \brief Object-size bound: a scene part farther from an already matched one than the two model parts can ever
    * be (joint-chain length between their centres plus both parts' largest semi-axes) is never tried. Default
    * true. */
  bool bound_by_object_size {true};
  /** \brief Interleave verification with the search (Sec. 2 of the paper: "the second and third steps can be
    * interleaved"): once the central part is matched, every new real match is followed by the structural checks
    * (configuration, rigid joints, joint limits) of the partial interpretation, and a failing subtree is pruned.
    * false = verify only at the leaves, as Algorithm 1. Default true. */
  bool interleave_verification {true};
  /** \brief Verify interpretations. false: every consistent leaf counts as verified with score = real matches,
    * which measures the bare tree search; the size threshold P still applies, P_c (a verification step) does not.
    * Default true. */
  bool verify {true};
  /** \brief Largest number of tree nodes expanded per search. Default 20000000; >= 1. */
  std::uint64_t max_nodes {20000000};
  /** \brief Largest number of interpretations verified per search. Default 20000; >= 1. */
  std::uint64_t max_verifications {20000};

  /** \brief The paper's Algorithm 1 (pcl_sq_recognize -paper_order 1): scene order, no object-size bound,
    * verification at the leaves only. */
  static SearchOptions
  paperAlgorithm ()
  {
    SearchOptions options;
    options.best_first = false;
    options.bound_by_object_size = false;
    options.interleave_verification = false;
    return options;
  }
};

/** \brief The best interpretation found by a search. */
struct SearchResult
{
  /** \brief False when no interpretation passed verification. */
  bool found {false};
  /** \brief Per model part (index-aligned with model.parts): the matched scene part index, or -1 (wildcard). */
  std::vector<int> assignment;
  /** \brief The verification of the best interpretation. */
  VerificationResult verification;
  /** \brief Tree nodes expanded. */
  std::uint64_t nodes {0};
  /** \brief Interpretations verified. */
  std::uint64_t verifications {0};
  /** \brief True when the search stopped at SearchOptions::max_nodes or max_verifications. */
  bool truncated {false};
};

/** \brief Depth-first interpretation-tree search for one object model in one set of scene parts (Krivic &
  * Solina 2004, Algorithm 1): levels are the model parts in the model's search order, every level ends with the
  * wildcard, a match is expanded only when consistent (unary V/V'/S/H, binary D to earlier levels), and a subtree
  * is pruned when even matching every remaining level (that has any candidate) cannot beat the best verified
  * interpretation or reach the size threshold P. Leaves are verified with an InterpretationVerifier.
  * Deterministic: ties are broken by scene index.
  */
class InterpretationTreeSearch
{
public:
  /** \brief Set the model (validated). */
  void setModel (const ObjectModel &model);
  /** \brief Get the model. */
  const ObjectModel &getModel () const { return model_; }
  /** \brief Set the scene parts; plane patches and invalid superquadrics are never matched. */
  void setSceneParts (const std::vector<SuperquadricPart> &parts);
  /** \brief Get the scene parts. */
  const std::vector<SuperquadricPart> &getSceneParts () const { return scene_; }
  /** \brief Set which scene parts each scene part covers (index-aligned with the scene; call after setSceneParts(),
    * which resets every part to cover itself). A group of parts (groupAdjacentParts()) appended to the scene covers
    * its members: an interpretation never matches two scene parts that cover a common part, and the extended volume
    * V' of a group counts neither its members nor other groups.
    * \param[in] members per scene part, the indices of the single parts it covers (a single part: itself)
    * \return false (with PCL_ERROR, nothing changed) when the sizes or indices do not fit the scene */
  bool setPartMembers (const std::vector<std::vector<int>> &members);
  /** \brief Get, per scene part, the single parts it covers. */
  const std::vector<std::vector<int>> &getPartMembers () const { return members_; }
  /** \brief Set the verifier used at the leaves (its model and scene must be the same; not owned). */
  void setVerifier (const InterpretationVerifier *verifier) { verifier_ = verifier; }
  /** \brief Get the verifier (may be null). */
  const InterpretationVerifier *getVerifier () const { return verifier_; }
  /** \brief Set the options. */
  void setOptions (const SearchOptions &options) { options_ = options; }
  /** \brief Get the options. */
  const SearchOptions &getOptions () const { return options_; }
  /** \brief Set a trace callback (empty = no trace); \a with_inconsistent: INCONSISTENT events too (many in large
    * scenes: for diagnosing a miss). */
  void
  setTraceCallback (const SearchTraceCallback &callback, bool with_inconsistent = false)
  {
    trace_ = callback;
    trace_inconsistent_ = with_inconsistent;
  }
  /** \brief Get the trace callback. */
  const SearchTraceCallback &getTraceCallback () const { return trace_; }

  /** \brief Run the search.
    * \param[in] excluded scene parts not to use (index-aligned with the scene; empty = none)
    */
  SearchResult
  search (const std::vector<bool> &excluded = {}) const;

private:
  struct State;
  void expand (State &state, std::size_t level, int real) const;
  void leaf (State &state, int real) const;
  const PartConstraints &constraintsOf (int part) const; // the model's, or none
  bool isSingle (int s) const;                                     // s covers itself only
  bool isFree (const std::vector<bool> &used, int s) const;        // none of s's members used
  void setUsed (std::vector<bool> &used, int s, bool value) const; // s's members
  double extendedVolumeOf (std::size_t s, double distance, int &neighbours) const;
  void emit (State &state, SearchEvent event, const std::string &reason, VerificationStage stage,
             double score) const;

  ObjectModel model_;
  std::vector<SuperquadricPart> scene_;
  const InterpretationVerifier *verifier_ {nullptr};
  SearchOptions options_;
  SearchTraceCallback trace_;
  bool trace_inconsistent_ {false};
  // Derived.
  std::vector<int> level_part_;                  // model part index of each level
  PartConstraints no_constraints_;               // a part without constraints (constraintsOf())
  int central_ {-1};
  std::vector<InertiaOrderedDescriptor> model_descriptors_;
  std::vector<ScenePartFeatures> features_;
  std::vector<Eigen::Vector3d> centres_;
  std::vector<double> volumes_;
  std::vector<bool> matchable_;
  std::vector<std::vector<int>> members_;        // per scene part: the single parts it covers
  std::vector<bool> volume_usable_;              // per scene part: counted in V' (matchable, covers itself only)
  std::vector<std::vector<double>> pair_bound_; // [part][part] largest centre distance (object-size bound)
  struct LevelDistance
  {
    int level;  // earlier level
    DistanceConstraint constraint;
  };
  std::vector<std::vector<LevelDistance>> level_distances_;
};

} // namespace superquadric
} // namespace pcl

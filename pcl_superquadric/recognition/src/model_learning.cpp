/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/math_utils.h>
#include <pcl/superquadric/recognition/model_learning.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>
#include <pcl/superquadric/recognition/support_plane.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Per recovered part: its finite points (total) and how many of them belong to each model part. */
struct Overlaps
{
  std::vector<int> total;
  std::vector<std::vector<int>> per_part;
  std::vector<Eigen::Vector3d> sum;  // of the points
  std::vector<double> sum_squares;   // of their squared norms
  /** Distance from the part's centre to its points' centroid, in units of their RMS distance from the centroid. */
  double centreOffset (std::size_t k, const Eigen::Vector3d &centre) const
  {
    if (total[k] == 0)
      return std::numeric_limits<double>::infinity ();
    const Eigen::Vector3d centroid = sum[k] / total[k];
    const double rms = std::sqrt (std::max (0.0, sum_squares[k] / total[k] - centroid.squaredNorm ()));
    const double offset = (centre - centroid).norm ();
    return rms > 0.0 ? offset / rms : (offset > 0.0 ? std::numeric_limits<double>::infinity () : 0.0);
  }
};

bool
computeOverlaps (const LearningExample &example, int parts, Overlaps &overlaps)
{
  const char *const who = "[pcl::superquadric::ModelLearning]";
  if (!example.cloud)
  {
    PCL_ERROR ("%s example '%s': no cloud\n", who, example.name.c_str ());
    return false;
  }
  if (example.truth.size () != example.cloud->size ())
  {
    PCL_ERROR ("%s example '%s': %zu truth entries for %zu points\n", who, example.name.c_str (),
               example.truth.size (), example.cloud->size ());
    return false;
  }
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t k = 0; k < example.parts.size (); ++k)
    if (!index.emplace (example.parts[k].label, k).second)
    {
      PCL_ERROR ("%s example '%s': two recovered parts have the label %u\n", who, example.name.c_str (),
                 example.parts[k].label);
      return false;
    }
  overlaps.total.assign (example.parts.size (), 0);
  overlaps.per_part.assign (example.parts.size (), std::vector<int> (parts, 0));
  overlaps.sum.assign (example.parts.size (), Eigen::Vector3d::Zero ());
  overlaps.sum_squares.assign (example.parts.size (), 0.0);
  for (std::size_t i = 0; i < example.cloud->size (); ++i)
  {
    const int t = example.truth[i];
    if (t < -1 || t >= parts)
    {
      PCL_ERROR ("%s example '%s': truth %d at point %zu is not a part index of a %d-part model\n", who,
                 example.name.c_str (), t, i, parts);
      return false;
    }
    const pcl::PointXYZL &p = (*example.cloud)[i];
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z) || p.label == 0)
      continue;
    const auto it = index.find (p.label);
    if (it == index.end ())
      continue;
    ++overlaps.total[it->second];
    const Eigen::Vector3d q (p.x, p.y, p.z);
    overlaps.sum[it->second] += q;
    overlaps.sum_squares[it->second] += q.squaredNorm ();
    if (t >= 0)
      ++overlaps.per_part[it->second][t];
  }
  return true;
}

/** Observed values of one quantity. */
struct Samples
{
  std::vector<double> values;
  void add (double v) { if (std::isfinite (v)) values.push_back (v); }
};

/** \a value rounded down (up) to 4 significant digits, so that written intervals read well and still contain
  * what they were computed from. */
double
roundOutward (double value, bool up)
{
  if (!(value > 0.0) || !std::isfinite (value))
    return value;
  const double scale = std::pow (10.0, 3 - std::floor (std::log10 (value)));
  const double r = (up ? std::ceil (value * scale) : std::floor (value * scale)) / scale;
  return up ? std::max (r, value) : std::min (r, value);
}

/** Drops the far outliers: values whose logarithm lies more than outlier_factor robust standard deviations (1.4826
  * MAD of the logarithms) from the median logarithm and that differ from the median by more than a factor
  * kMinOutlierRatio. Every learned quantity is positive and the wild ones (a superquadric fitted to a near-flat
  * patch, metres across) are off by orders of magnitude, so the test is on a log scale, and a value within a
  * factor 10 of the median is never dropped (pole displacements, for one, are bimodal: a refit that slides along
  * a limb moves its poles several times more than one that does not). Returns the number dropped. */
constexpr double kMinOutlierRatio = 10.0;

int
dropFarOutliers (std::vector<double> &v, double outlier_factor)
{
  if (!(outlier_factor > 0.0) || v.size () < 4)
    return 0;
  std::vector<double> logs;
  for (const double x : v)
    logs.push_back (std::log (std::max (x, 1e-12)));
  const auto median = [] (std::vector<double> x) {
    std::sort (x.begin (), x.end ());
    const std::size_t n = x.size ();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  };
  const double m = median (logs);
  std::vector<double> deviation;
  for (const double l : logs)
    deviation.push_back (std::abs (l - m));
  const double limit = std::max (outlier_factor * 1.4826 * median (deviation), std::log (kMinOutlierRatio));
  std::vector<double> kept;
  for (std::size_t i = 0; i < v.size (); ++i)
    if (std::abs (logs[i] - m) <= limit)
      kept.push_back (v[i]);
  const int dropped = static_cast<int> (v.size () - kept.size ());
  v = kept;
  return dropped;
}

/** [lo, hi] after dropping far outliers and trimming; false with too few observations. */
bool
observedRange (Samples samples, const LearningOptions &options, double &lo, double &hi, int &outliers)
{
  std::vector<double> &v = samples.values;
  outliers = 0;
  if (static_cast<int> (v.size ()) < std::max (1, options.min_observations))
    return false;
  outliers = dropFarOutliers (v, options.outlier_factor);
  std::sort (v.begin (), v.end ());
  const std::size_t k = static_cast<std::size_t> (std::floor (options.trim * static_cast<double> (v.size ())));
  lo = v[k];
  hi = v[v.size () - 1 - k];
  return true;
}

/** What was observed of one quantity: its observation count and, when there are enough, the observed range
  * (learned = true). */
LearnedQuantity
observe (const std::string &what, const Samples &samples, const LearningOptions &options)
{
  LearnedQuantity q;
  q.what = what;
  q.observations = static_cast<int> (samples.values.size ());
  double lo = 0.0, hi = 0.0;
  if (observedRange (samples, options, lo, hi, q.outliers))
  {
    q.learned = true;
    q.observed_min = lo;
    q.observed_max = hi;
  }
  return q;
}

/** Learns an interval, or keeps \a kept (which may be absent). */
LearnedQuantity
learnInterval (const std::string &what, const Samples &samples, const LearningOptions &options,
               std::optional<Interval> &interval)
{
  LearnedQuantity q = observe (what, samples, options);
  if (q.learned)
    interval = Interval {roundOutward (std::max (0.0, q.observed_min * (1.0 - options.margin)), false),
                         roundOutward (std::max (0.0, q.observed_max * (1.0 + options.margin)), true)};
  q.constrained = interval.has_value ();
  if (interval)
    q.written = *interval;
  return q;
}

/** Learns a threshold (the trimmed maximum times 1 + margin), or keeps \a threshold. */
LearnedQuantity
learnThreshold (const std::string &what, const Samples &samples, const LearningOptions &options, double &threshold)
{
  LearnedQuantity q = observe (what, samples, options);
  if (q.learned)
    threshold = roundOutward (q.observed_max * (1.0 + options.margin), true);
  q.written = Interval {0.0, threshold};
  return q;
}

/** The up axis: the mean direction of the examples' support normals (central part's frame) and the learned limit
  * on their angle to it; too few observations keep the input's (VerificationParameters::up_axis, max_up_angle). */
void
learnUpAxis (const std::vector<Eigen::Vector3d> &normals, const LearningOptions &options,
             VerificationParameters &verification, LearningReport &report)
{
  report.up_observations = static_cast<int> (normals.size ());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero ();
  for (const Eigen::Vector3d &u : normals)
    sum += u;
  Samples angles;
  if (sum.norm () > 1e-9)
  {
    // Rounded to three decimals before normalising (a value that small changes of the data leave alone); the angles
    // are measured to the axis as written.
    Eigen::Vector3d axis = sum.normalized ();
    axis = (axis * 1000.0).array ().round () / 1000.0;
    report.up_axis = axis.normalized ();
    for (const Eigen::Vector3d &u : normals)
      angles.values.push_back (directionAngle (u, report.up_axis) * 180.0 / M_PI);
  }
  double limit_deg = verification.max_up_angle * 180.0 / M_PI;
  report.up_angle = learnThreshold ("up angle", angles, options, limit_deg);
  report.up_angle.constrained = report.up_angle.learned || verification.up_axis.has_value ();
  if (report.up_angle.learned)
  {
    verification.up_axis = report.up_axis;
    verification.max_up_angle = std::min (180.0, limit_deg) * M_PI / 180.0;
    report.up_angle.written.max = std::min (180.0, limit_deg);
  }
}

/** Range points per recovered part (the recognition's rule: finite points carrying the part's label). */
std::vector<Eigen::Matrix3Xd>
regions (const LearningExample &example, const Overlaps &overlaps)
{
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t k = 0; k < example.parts.size (); ++k)
    index.emplace (example.parts[k].label, k);
  std::vector<Eigen::Matrix3Xd> out (example.parts.size ());
  for (std::size_t k = 0; k < out.size (); ++k)
    out[k].resize (3, overlaps.total[k]);
  std::vector<Eigen::Index> filled (out.size (), 0);
  for (const pcl::PointXYZL &p : *example.cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z) || p.label == 0)
      continue;
    const auto it = index.find (p.label);
    if (it != index.end ())
      out[it->second].col (filled[it->second]++) = Eigen::Vector3d (p.x, p.y, p.z);
  }
  return out;
}

/** Per model part: the observations of every quantity. */
struct PartSamples
{
  Samples volume, extended_volume;
  std::array<Samples, 3> size;
  std::array<Samples, 2> shape;
  std::map<std::string, Samples> distance;
  Samples refit; // E (parts without D_i) or D_i
  int recovered {0};
  int extra {0};
  int off_centre {0};
};

/** The value at index floor (q (n - 1)) of the sorted \a values (not empty). */
int
quantile (std::vector<int> values, double q)
{
  std::sort (values.begin (), values.end ());
  return values[static_cast<std::size_t> (std::floor (q * static_cast<double> (values.size () - 1)))];
}

/** Verification model: P, P_c, E and D_i open, so that the refit errors of the correct interpretation can be read
  * (the structural checks stay as the model has them). */
ObjectModel
openVerificationModel (const ObjectModel &model)
{
  ObjectModel open = model;
  open.verification.min_real_matches = 1;
  open.verification.min_connected_matches = 0;
  open.verification.max_fit_error = 1e12;
  for (auto &d : open.verification.max_pole_displacement)
    d.second = 1e12;
  return open;
}
} // namespace

std::vector<int>
truthFromScannerLabels (const std::vector<std::uint32_t> &labels, int object, int parts)
{
  std::vector<int> truth (labels.size (), -1);
  if (object < 0 || parts <= 0)
    return truth;
  const std::uint64_t first = 100ull * static_cast<std::uint64_t> (object) + 1;
  for (std::size_t i = 0; i < labels.size (); ++i)
    if (labels[i] >= first && labels[i] < first + static_cast<std::uint64_t> (std::min (parts, 99)))
      truth[i] = static_cast<int> (labels[i] - first);
  return truth;
}

bool
ModelLearning::assign (const LearningExample &example, std::vector<int> &assignment) const
{
  const int n = static_cast<int> (model_.parts.size ());
  Overlaps overlaps;
  if (!computeOverlaps (example, n, overlaps))
    return false;
  assignment.assign (example.parts.size (), -1);
  for (std::size_t k = 0; k < example.parts.size (); ++k)
  {
    const SuperquadricPart &part = example.parts[k];
    if (part.type != PartModelType::SUPERQUADRIC || !part.model.isValid () || overlaps.total[k] < options_.min_points)
      continue;
    if (options_.max_centre_offset > 0.0 &&
        overlaps.centreOffset (k, part.model.getTranslation ()) > options_.max_centre_offset)
      continue;
    const auto &c = overlaps.per_part[k];
    const int best = static_cast<int> (std::max_element (c.begin (), c.end ()) - c.begin ()); // first of ties
    if (c[best] > 0 && c[best] >= options_.min_overlap * overlaps.total[k])
      assignment[k] = best;
  }
  return true;
}

bool
ModelLearning::learn (const std::vector<LearningExample> &examples, ObjectModel &learned,
                      LearningReport &report) const
{
  const char *const who = "[pcl::superquadric::ModelLearning::learn]";
  const LearningOptions &o = options_;
  if (examples.empty ())
  {
    PCL_ERROR ("%s no examples\n", who);
    return false;
  }
  if (model_.parts.empty () || model_.partIndex (model_.central_part) < 0)
  {
    PCL_ERROR ("%s the input model has no parts or no central part (load it with loadObjectModel)\n", who);
    return false;
  }
  if (!(o.margin >= 0.0 && o.margin <= 10.0) || !(o.min_overlap > 0.0 && o.min_overlap <= 1.0) ||
      !(o.trim >= 0.0 && o.trim < 0.5) || !(o.outlier_factor >= 0.0) ||
      !(o.p_quantile >= 0.0 && o.p_quantile <= 1.0) || !(o.score_margin >= 0.0 && o.score_margin <= 1.0) ||
      o.open_joint_samples < 0 || o.open_joint_samples > 1000 ||
      o.min_points < 1 || o.min_observations < 1 ||
      o.min_real_matches < 1 || !(o.max_centre_offset >= 0.0))
  {
    PCL_ERROR ("%s options out of range (margin in [0, 10], min_overlap in (0, 1], trim in [0, 0.5), outlier_factor "
               "and max_centre_offset >= 0, p_quantile and score_margin in [0, 1], open_joint_samples in [0, 1000], "
               "min_points, min_observations and min_real_matches >= 1)\n",
               who);
    return false;
  }
  const int n = static_cast<int> (model_.parts.size ());
  const int central = model_.partIndex (model_.central_part);
  std::vector<int> order_rank (n, 0);
  for (std::size_t r = 0; r < model_.search_order.size (); ++r)
    if (model_.partIndex (model_.search_order[r]) >= 0)
      order_rank[model_.partIndex (model_.search_order[r])] = static_cast<int> (r);

  // The constraint set to learn, per part: the input's, V everywhere, and with all_constraints S, H and D to the
  // joint parent.
  std::map<std::string, PartConstraints> constraints = model_.constraints;
  std::vector<std::array<bool, 3>> learn_size (n, {false, false, false});
  std::vector<std::array<bool, 2>> learn_shape (n, {false, false});
  std::vector<std::set<std::string>> added_distance (n);
  for (int p = 0; p < n; ++p)
  {
    PartConstraints &c = constraints[model_.parts[p].name];
    for (int l = 0; l < 3; ++l)
      learn_size[p][l] = o.all_constraints || c.size[l].has_value ();
    for (int m = 0; m < 2; ++m)
      learn_shape[p][m] = o.all_constraints || c.shape[m].has_value ();
    const Joint *joint = model_.parentJoint (model_.parts[p].name);
    if (o.all_constraints && joint && order_rank[model_.partIndex (joint->parent)] < order_rank[p])
    {
      const bool present = std::any_of (c.distances.begin (), c.distances.end (),
                                        [joint] (const DistanceConstraint &d) { return d.other == joint->parent; });
      if (!present)
      {
        c.distances.push_back (DistanceConstraint {joint->parent, Interval {0.0, 0.0}});
        added_distance[p].insert (joint->parent);
      }
    }
  }

  std::vector<PartSamples> samples (n);
  std::vector<Eigen::Vector3d> up_normals; // per verified example: the support normal in the central part's frame
  report = LearningReport ();
  report.examples = static_cast<int> (examples.size ());
  const ObjectModel open = openVerificationModel (model_);
  VerificationOptions verification_options = o.verification;
  verification_options.score_margin = 1.0; // the learner observes the open model's refits; it never rejects them
  verification_options.open_joint_samples = 0;
  InterpretationVerifier joints; // only its model: the recovered parts joined to the central part
  joints.setModel (open);
  for (const LearningExample &example : examples)
  {
    Overlaps overlaps;
    if (!computeOverlaps (example, n, overlaps))
      return false;
    std::vector<int> assignment;
    assign (example, assignment);
    // Representatives: per model part the assigned recovered part with the most of its points.
    std::vector<int> rep (n, -1);
    for (std::size_t k = 0; k < assignment.size (); ++k)
    {
      const int p = assignment[k];
      if (p < 0)
        continue;
      if (rep[p] < 0 || overlaps.per_part[k][p] > overlaps.per_part[rep[p]][p])
        rep[p] = static_cast<int> (k);
    }
    int recovered = 0;
    for (std::size_t k = 0; k < assignment.size (); ++k)
    {
      if (assignment[k] >= 0 && rep[assignment[k]] != static_cast<int> (k))
        ++samples[assignment[k]].extra;
      // Left out by the centre-offset rule only: counted for the report.
      const SuperquadricPart &part = example.parts[k];
      if (assignment[k] < 0 && part.type == PartModelType::SUPERQUADRIC && part.model.isValid () &&
          overlaps.total[k] >= o.min_points)
      {
        const auto &c = overlaps.per_part[k];
        const int best = static_cast<int> (std::max_element (c.begin (), c.end ()) - c.begin ());
        if (c[best] > 0 && c[best] >= o.min_overlap * overlaps.total[k])
          ++samples[best].off_centre;
      }
    }
    // The matcher's per-scene-part quantities.
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> volumes;
    std::vector<bool> usable;
    for (const SuperquadricPart &part : example.parts)
    {
      const bool ok = part.type == PartModelType::SUPERQUADRIC && part.model.isValid ();
      usable.push_back (ok);
      centres.push_back (ok ? part.model.getTranslation () : Eigen::Vector3d::Zero ());
      volumes.push_back (ok ? part.model.volume () : 0.0);
    }
    for (int p = 0; p < n; ++p)
    {
      if (rep[p] < 0)
        continue;
      ++recovered;
      PartSamples &s = samples[p];
      ++s.recovered;
      const SuperquadricPart &part = example.parts[rep[p]];
      const PartConstraints &c = constraints[model_.parts[p].name];
      const InertiaOrderedDescriptor d = inertiaOrderedDescriptor (part.model);
      if (c.extended_volume)
      {
        int neighbours = 0;
        const double sum = extendedVolume (centres, volumes, rep[p], c.extended_distance, usable, neighbours);
        if (neighbours > 0)
          s.extended_volume.add (sum);
        else
          s.volume.add (volumes[rep[p]]);
      }
      else
        s.volume.add (volumes[rep[p]]);
      for (int l = 0; l < 3; ++l)
        s.size[l].add (d.size[l]);
      for (int m = 0; m < 2; ++m)
        s.shape[m].add (d.shape[m]);
      for (const DistanceConstraint &dc : c.distances)
      {
        const int q = model_.partIndex (dc.other);
        if (q >= 0 && rep[q] >= 0)
          s.distance[dc.other].add ((centres[rep[p]] - centres[rep[q]]).norm ());
      }
    }
    report.recovered_per_example.push_back (recovered);
    report.connected_per_example.push_back (rep[central] >= 0 ? joints.connectedMatches (rep) : -1);
    if (o.learn_verification && rep[central] >= 0)
    {
      InterpretationVerifier verifier;
      verifier.setModel (open);
      verifier.setSceneParts (example.parts);
      verifier.setRegions (regions (example, overlaps));
      verifier.setOptions (verification_options);
      // The largest correct interpretation the recognition could accept: from the central part, each recovered
      // part in search order is kept when the interpretation still passes the structural checks.
      std::vector<int> consistent (n, -1);
      consistent[central] = rep[central];
      for (const std::string &name : model_.search_order)
      {
        const int p = model_.partIndex (name);
        if (p < 0 || p == central || rep[p] < 0)
          continue;
        consistent[p] = rep[p];
        if (!verifier.checkStructure (consistent).accepted ())
          consistent[p] = -1;
      }
      const VerificationResult result = verifier.verify (consistent);
      if (result.accepted ())
      {
        ++report.verified_examples;
        SupportPlane support;
        if (o.learn_up_axis && findSupportPlane (example.parts, support))
          up_normals.push_back (result.pose.rotation ().transpose () * support.normal);
        for (int p = 0; p < n; ++p)
          if (consistent[p] >= 0 && p < static_cast<int> (result.part_error.size ()) && result.part_error[p] >= 0.0)
            samples[p].refit.add (result.part_error[p]);
      }
    }
  }

  // Intervals.
  ObjectModel out = model_;
  Samples fit_errors; // E: parts without D_i
  for (int p = 0; p < n; ++p)
  {
    const std::string &name = model_.parts[p].name;
    PartConstraints c = constraints[name];
    PartSamples &s = samples[p];
    PartLearningReport pr;
    pr.part = name;
    pr.recovered = s.recovered;
    pr.extra = s.extra;
    pr.off_centre = s.off_centre;
    pr.quantities.push_back (learnInterval ("volume", s.volume, o, c.volume));
    if (c.extended_volume)
      pr.quantities.push_back (learnInterval ("extended_volume", s.extended_volume, o, c.extended_volume));
    for (int l = 0; l < 3; ++l)
      if (learn_size[p][l])
        pr.quantities.push_back (learnInterval ("size a'_" + std::to_string (l + 1), s.size[l], o, c.size[l]));
    for (int m = 0; m < 2; ++m)
      if (learn_shape[p][m])
        pr.quantities.push_back (learnInterval ("shape e'_" + std::to_string (m + 1), s.shape[m], o, c.shape[m]));
    std::vector<DistanceConstraint> distances;
    for (const DistanceConstraint &dc : c.distances)
    {
      std::optional<Interval> interval;
      if (!added_distance[p].count (dc.other))
        interval = dc.distance;
      pr.quantities.push_back (learnInterval ("distance to " + dc.other, s.distance[dc.other], o, interval));
      if (interval)
        distances.push_back (DistanceConstraint {dc.other, *interval});
    }
    c.distances = distances;
    // Drop constraints that were to be added but could not be learned (no input value to keep).
    const auto present = [] (const auto &x) { return x.has_value (); };
    if (!c.volume && !c.extended_volume && std::none_of (c.size.begin (), c.size.end (), present) &&
        std::none_of (c.shape.begin (), c.shape.end (), present) && c.distances.empty () &&
        !model_.constraints.count (name))
      out.constraints.erase (name);
    else
      out.constraints[name] = c;
    const auto d = model_.verification.max_pole_displacement.find (name);
    if (d != model_.verification.max_pole_displacement.end ())
    {
      if (o.learn_verification)
        pr.quantities.push_back (learnThreshold ("D", s.refit, o, out.verification.max_pole_displacement[name]));
    }
    else
      fit_errors.values.insert (fit_errors.values.end (), s.refit.values.begin (), s.refit.values.end ());
    report.parts.push_back (pr);
  }
  if (o.learn_verification)
  {
    PartLearningReport pr;
    pr.part = "(reliable parts)";
    pr.quantities.push_back (learnThreshold ("E", fit_errors, o, out.verification.max_fit_error));
    report.parts.push_back (pr);
    if (o.score_margin < 1.0)
      out.verification.score_margin = o.score_margin;
    out.verification.open_joint_samples = o.open_joint_samples;
    if (o.learn_up_axis)
      learnUpAxis (up_normals, o, out.verification, report);
  }
  // P.
  out.verification.min_real_matches =
      std::max (1, std::min (n, std::max (o.min_real_matches, quantile (report.recovered_per_example, o.p_quantile))));
  report.min_real_matches = out.verification.min_real_matches;
  report.min_real_matches_learned = true;
  // P_c, the same quantile of the joined counts.
  out.verification.min_connected_matches = 0;
  if (o.learn_min_connected)
  {
    // Over the examples whose central part was recovered: without it no interpretation can be verified.
    std::vector<int> joined;
    for (const int c : report.connected_per_example)
      if (c >= 0)
        joined.push_back (c);
    // At most P - 1: one of P matches may hang below a wildcard (an upper and a lower limb recovered as one
    // part and matched as the lower is common), so P_c = 0 (not checked) for P = 1.
    if (!joined.empty ())
      out.verification.min_connected_matches =
          std::max (0, std::min (out.verification.min_real_matches - 1, quantile (joined, o.p_quantile)));
  }
  report.min_connected_matches = out.verification.min_connected_matches;
  learned = out;
  return true;
}

std::string
toText (const LearningReport &report)
{
  std::ostringstream s;
  s << report.examples << " examples, " << report.verified_examples
    << " with the central part recovered and refitted; model parts recovered per example:";
  for (const int r : report.recovered_per_example)
    s << " " << r;
  s << "\njoined to the central part through recovered joints, per example:";
  for (const int r : report.connected_per_example)
    s << " " << (r >= 0 ? std::to_string (r) : std::string ("-"));
  s << "\n";
  for (const PartLearningReport &p : report.parts)
  {
    if (p.part.empty () || p.part[0] != '(')
      s << p.part << ": recovered in " << p.recovered << " examples, " << p.extra << " extra parts, " << p.off_centre
        << " left out (centre off its points)\n";
    for (const LearnedQuantity &q : p.quantities)
    {
      s << "  " << p.part << " " << q.what << ": " << q.observations << " observations, ";
      if (q.learned)
        s << (q.outliers ? std::to_string (q.outliers) + " far outliers dropped, " : std::string ())
          << "observed [" << q.observed_min << ", " << q.observed_max << "] -> ";
      else if (!q.constrained)
      {
        s << "too few, not constrained\n";
        continue;
      }
      else
        s << "too few, kept the input's: ";
      if (q.what == "E" || q.what == "D")
        s << q.written.max << "\n";
      else
        s << "[" << q.written.min << ", " << q.written.max << "]\n";
    }
  }
  if (report.up_observations > 0 || report.up_angle.learned)
  {
    const LearnedQuantity &q = report.up_angle;
    s << "  up axis: " << report.up_observations << " observations";
    if (q.learned)
      s << ", axis (" << report.up_axis.x () << ", " << report.up_axis.y () << ", " << report.up_axis.z ()
        << ") in the central part's frame, angle observed [" << q.observed_min << ", " << q.observed_max << "] -> "
        << q.written.max << " degrees\n";
    else
      s << ", too few, " << (q.constrained ? "kept the input's\n" : "not constrained\n");
  }
  s << "P = " << report.min_real_matches << ", P_c = " << report.min_connected_matches << "\n";
  return s.str ();
}

} // namespace superquadric
} // namespace pcl

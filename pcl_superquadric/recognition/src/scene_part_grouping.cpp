/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/scene_part_grouping.h>

#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/segmentation/part_seam.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>

namespace pcl
{
namespace superquadric
{
namespace
{
constexpr Eigen::Index kMaxFitPoints = 2000;
constexpr double kCoarseRmsFactor = 2.0;

bool
finite (const pcl::PointXYZL &p)
{
  return std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z);
}

/** Distance of a point to a scene part's own model: radial for a superquadric, to the plane for a plane. */
double
ownDistance (const SuperquadricPart &part, const Eigen::Vector3d &point)
{
  if (part.type == PartModelType::PLANE)
    return std::abs (part.model.getRotation ().col (2).dot (point - part.model.getTranslation ()));
  return part.model.radialDistance (point);
}

double
rmsOf (const PartModel &model, const Eigen::Matrix3Xd &points)
{
  double sum = 0.0;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    sum += std::pow (model.distance (points.col (i)), 2);
  return points.cols () > 0 ? std::sqrt (sum / static_cast<double> (points.cols ())) : 0.0;
}
} // namespace

bool
groupAdjacentParts (const pcl::PointCloud<pcl::PointXYZL> &cloud, const std::vector<SuperquadricPart> &parts,
                    const PartGroupingOptions &options, std::vector<ScenePartGroup> &groups, std::string &error)
{
  groups.clear ();
  if (!cloud.isOrganized () || cloud.height < 2)
  {
    error = "part grouping needs an organized (range image) cloud; this one is " + std::to_string (cloud.width) +
            " x " + std::to_string (cloud.height);
    return false;
  }
  if (!(options.max_gap_factor > 0.0) || !std::isfinite (options.max_gap_factor) || options.min_contact < 1 ||
      !(options.max_rms_ratio > 0.0) || !std::isfinite (options.max_rms_ratio) || !(options.min_rms >= 0.0) ||
      !std::isfinite (options.min_rms) || options.min_region_points < 1 || options.max_members < 2 ||
      options.max_candidates < 1 || !(options.max_concave_fold_deg >= 0.0) ||
      !(options.max_convex_fold_deg >= 0.0) || options.seam_band < 1)
  {
    error = "invalid part grouping options (gap factor and RMS ratio must be finite and > 0, RMS floor finite and "
            ">= 0, contact, region size, candidates and seam band >= 1, members >= 2, concave and convex folds >= 0 "
            "degrees)";
    return false;
  }
  const Eigen::Vector3d view_point = cloud.sensor_origin_.head<3> ().cast<double> ();
  if (!view_point.allFinite ())
  {
    error = "the cloud's sensor origin (VIEWPOINT) is not finite";
    return false;
  }

  // Regions by label (scene parts only) and their touching image-neighbour pairs.
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < parts.size (); ++i)
    index.emplace (parts[i].label, i);
  std::vector<std::vector<Eigen::Vector3d>> regions (parts.size ());
  for (const auto &p : cloud)
  {
    const auto it = p.label != 0 && finite (p) ? index.find (p.label) : index.end ();
    if (it != index.end ())
      regions[it->second].push_back (p.getVector3fMap ().cast<double> ());
  }
  const double spacing = medianNeighbourSpacing (cloud);
  std::vector<PartSeam> seams;
  if (spacing > 0.0 && !findPartSeams (cloud, options.max_gap_factor * spacing, options.seam_band, seams, error))
    return false;
  const auto usable = [&] (std::size_t i) {
    const SuperquadricPart &part = parts[i];
    return static_cast<int> (regions[i].size ()) >= options.min_region_points &&
           (part.type == PartModelType::PLANE || (part.type == PartModelType::SUPERQUADRIC && part.model.isValid ()));
  };
  // Touching pairs of usable parts; those meeting in a concave fold (two solids, not one split) or across a sharp
  // ridge (two faces of a box) never share a group.
  std::vector<std::vector<std::size_t>> neighbours (parts.size ());
  std::set<std::pair<std::size_t, std::size_t>> creased;
  for (const PartSeam &seam : seams)
  {
    const auto a = index.find (seam.label_a), b = index.find (seam.label_b);
    if (a == index.end () || b == index.end () || seam.contacts < options.min_contact || !usable (a->second) ||
        !usable (b->second))
      continue;
    neighbours[a->second].push_back (b->second);
    neighbours[b->second].push_back (a->second);
    if (seam.fold_deg < -options.max_concave_fold_deg || seam.fold_deg > options.max_convex_fold_deg)
      creased.insert (std::minmax (a->second, b->second));
  }
  const auto creaseFree = [&] (const std::vector<std::size_t> &members) {
    for (std::size_t x = 0; x < members.size (); ++x)
      for (std::size_t y = x + 1; y < members.size (); ++y)
        if (creased.count (std::minmax (members[x], members[y])))
          return false;
    return true;
  };

  const SuperquadricFamily family;
  // One superquadric for the union of some parts' regions, kept when it explains them nearly as well as their own
  // models do.
  const auto fitGroup = [&] (const std::vector<std::size_t> &members) -> std::optional<ScenePartGroup> {
    Eigen::Index total = 0;
    for (const std::size_t m : members)
      total += static_cast<Eigen::Index> (regions[m].size ());
    Eigen::Matrix3Xd points (3, total);
    double own = 0.0;
    Eigen::Index filled = 0;
    for (const std::size_t m : members)
      for (const Eigen::Vector3d &p : regions[m])
      {
        points.col (filled++) = p;
        own += std::pow (ownDistance (parts[m], p), 2);
      }
    const double members_rms = std::sqrt (own / static_cast<double> (total));
    // The fit on at most kMaxFitPoints points taken evenly; the RMS on all of them.
    const Eigen::Index stride = (total + kMaxFitPoints - 1) / kMaxFitPoints;
    Eigen::Matrix3Xd sample (3, (total + stride - 1) / stride);
    for (Eigen::Index i = 0; i < sample.cols (); ++i)
      sample.col (i) = points.col (i * stride);
    // Warm start from the largest superquadric member.
    std::unique_ptr<SuperquadricPartModel> warm;
    std::size_t largest = 0;
    for (const std::size_t m : members)
      if (parts[m].type == PartModelType::SUPERQUADRIC && regions[m].size () > largest)
      {
        largest = regions[m].size ();
        warm = std::make_unique<SuperquadricPartModel> (parts[m].model);
      }
    const std::unique_ptr<PartModel> coarse = family.fit (sample, warm.get ());
    const double bound = options.max_rms_ratio * std::max (members_rms, options.min_rms);
    // The final fit (restarts, depth prior) costs most of the time: only for a coarse fit within twice the bound.
    if (!coarse || !(rmsOf (*coarse, sample) <= kCoarseRmsFactor * bound))
      return std::nullopt;
    const std::unique_ptr<PartModel> model = family.refine (sample, *coarse, view_point);
    if (!model)
      return std::nullopt;
    const double rms = rmsOf (*model, points);
    ScenePartGroup group;
    group.part = model->toPart ();
    if (!(rms <= bound) ||
        group.part.type != PartModelType::SUPERQUADRIC || !group.part.model.isValid ())
      return std::nullopt;
    group.part.support = static_cast<std::uint32_t> (total);
    group.part.fit_error = static_cast<float> (rms);
    for (const std::size_t m : members)
      group.members.push_back (parts[m].label);
    std::sort (group.members.begin (), group.members.end ());
    group.rms = rms;
    group.members_rms = members_rms;
    return group;
  };

  // Pairs of touching parts, then groups grown by one touching part at a time (each candidate once), up to
  // max_members; every level's fits in parallel, kept in the candidates' order.
  std::vector<std::vector<std::size_t>> candidates;
  for (std::size_t a = 0; a < parts.size (); ++a)
    for (const std::size_t b : neighbours[a])
      if (a < b && creaseFree ({a, b}))
        candidates.push_back ({a, b});
  std::set<std::vector<std::size_t>> tried (candidates.begin (), candidates.end ());
  const auto byLabels = [&] (const std::vector<std::size_t> &x, const std::vector<std::size_t> &y) {
    std::vector<std::uint32_t> lx, ly;
    for (const std::size_t m : x)
      lx.push_back (parts[m].label);
    for (const std::size_t m : y)
      ly.push_back (parts[m].label);
    std::sort (lx.begin (), lx.end ());
    std::sort (ly.begin (), ly.end ());
    return lx < ly;
  };
  for (int size = 2; size <= options.max_members && !candidates.empty (); ++size)
  {
    std::sort (candidates.begin (), candidates.end (), byLabels);
    if (static_cast<int> (candidates.size ()) > options.max_candidates)
      candidates.resize (static_cast<std::size_t> (options.max_candidates));
    std::vector<std::optional<ScenePartGroup>> found (candidates.size ());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t> (candidates.size ()); ++k)
      found[k] = fitGroup (candidates[k]);
    std::vector<std::vector<std::size_t>> next;
    for (std::size_t k = 0; k < candidates.size (); ++k)
    {
      if (!found[k])
        continue;
      groups.push_back (std::move (*found[k]));
      for (const std::size_t m : candidates[k])
        for (const std::size_t n : neighbours[m])
        {
          if (std::find (candidates[k].begin (), candidates[k].end (), n) != candidates[k].end ())
            continue;
          std::vector<std::size_t> grown = candidates[k];
          grown.push_back (n);
          std::sort (grown.begin (), grown.end ());
          if (tried.insert (grown).second && creaseFree (grown))
            next.push_back (grown);
        }
    }
    candidates = std::move (next);
  }
  return true;
}

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/segmentation/region_outline.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/segmentation/seen_free_space.h>
#include <pcl/superquadric/fitting/silhouette_prior.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include "scene_rendering.h"
#include "synthetic_clouds.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

using namespace pcl::superquadric;
using namespace pcl::superquadric::test;

namespace
{
/** A w x h image of a flat square (region 0, pixels [4, 12) both ways, range 1) in front of a wall at range 2,
  * seen by a sensor at the origin looking along +z; 1 mm pixels. */
struct SquareScene
{
  OrganizedPoints grid;
  std::vector<int> owner;
  std::vector<int> members;

  SquareScene ()
  {
    grid.width = grid.height = 16;
    for (int v = 0; v < 16; ++v)
      for (int u = 0; u < 16; ++u)
      {
        const bool inside = u >= 4 && u < 12 && v >= 4 && v < 12;
        const double z = inside ? 1.0 : 2.0;
        grid.points.emplace_back ((u - 8) * 0.001 * z, (v - 8) * 0.001 * z, z);
        grid.valid.push_back (1);
        owner.push_back (inside ? 0 : -1);
        if (inside)
          members.push_back (v * 16 + u);
      }
  }
};

/** The side facing the sensor (at the origin, looking along +z) of a limb 2 m away (radius 0.05, half length 0.2,
  * its axis along x), and an outline made of all its points. */
void
limbSurface (Eigen::Matrix3Xd &points, PartOutline &outline)
{
  const Superquadric limb (Eigen::Vector3d (0.05, 0.05, 0.2), 0.3, 1.0, Eigen::Vector3d (0.0, 0.0, 2.0),
                           rotationFromEulerZYZ (Eigen::Vector3d (0.0, M_PI / 2.0, 0.0)));
  points = oneSidedSurface (limb, 600, 0.0005, Eigen::Vector3d::UnitZ (), 5);
  outline.points = points;
  outline.ends.assign (static_cast<std::size_t> (points.cols ()), 1);
}

/** A box face seen frontally: 40 x 20 points at z = 2 m, and its outline, every point ending the part. */
void
boxFace (Eigen::Matrix3Xd &points, PartOutline &outline)
{
  points.resize (3, 40 * 20);
  std::vector<Eigen::Vector3d> edge;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 40; ++i)
    {
      const Eigen::Vector3d p (-0.2 + 0.4 * i / 39.0, -0.1 + 0.2 * j / 19.0, 2.0);
      points.col (j * 40 + i) = p;
      if (i == 0 || j == 0 || i == 39 || j == 19)
        edge.push_back (p);
    }
  outline.points.resize (3, static_cast<Eigen::Index> (edge.size ()));
  for (std::size_t k = 0; k < edge.size (); ++k)
    outline.points.col (static_cast<Eigen::Index> (k)) = edge[k];
  outline.ends.assign (edge.size (), 1);
}
} // namespace

TEST (RegionOutline, EndsWhereTheBackgroundIsSeenPastTheRegion)
{
  SquareScene scene;
  const PartOutline outline = regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.001);
  ASSERT_TRUE (outline.consistent ());
  EXPECT_EQ (outline.points.cols (), 28); // the 8 x 8 square's border pixels
  EXPECT_EQ (std::count (outline.ends.begin (), outline.ends.end (), 1), 28);
}

TEST (RegionOutline, OpenWhereSomethingNearerOrNothingLiesBeyond)
{
  SquareScene scene;
  // Left of the square (u = 3): a nearer occluder; right of it (u = 12): a shadow. Above (v = 3): another region at
  // the square's range (where another part begins); below (v = 12): stray points of the square's own surface, then
  // the wall.
  for (int v = 0; v < 16; ++v)
  {
    scene.grid.points[v * 16 + 3].z () = 0.5;
    scene.grid.valid[v * 16 + 12] = 0;
  }
  for (int u = 4; u < 12; ++u)
  {
    scene.grid.points[3 * 16 + u].z () = 1.0;
    scene.owner[3 * 16 + u] = 1;
    scene.grid.points[12 * 16 + u].z () = 1.0004;
  }
  const PartOutline outline = regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.001);
  ASSERT_TRUE (outline.consistent ());
  const auto ends = [&] (int u, int v) {
    for (Eigen::Index i = 0; i < outline.points.cols (); ++i)
      if ((outline.points.col (i) - scene.grid.points[v * 16 + u]).norm () < 1e-12)
        return static_cast<int> (outline.ends[static_cast<std::size_t> (i)]);
    return -1;
  };
  EXPECT_EQ (ends (4, 7), 0);  // occluder in front
  EXPECT_EQ (ends (11, 7), 0); // shadow
  EXPECT_EQ (ends (7, 4), 1);  // another part begins
  EXPECT_EQ (ends (7, 11), 1); // the wall behind a stray pixel of the same surface
  // An occluder nearer by less than the tolerance still ends the part; by more, it does not.
  for (int u = 4; u < 12; ++u)
    scene.grid.points[3 * 16 + u].z () = 0.9995;
  const auto endingTop = [&] (const PartOutline &o) {
    int count = 0;
    for (Eigen::Index i = 0; i < o.points.cols (); ++i)
      count += o.points (1, i) == scene.grid.points[4 * 16 + 7].y () && o.ends[static_cast<std::size_t> (i)];
    return count;
  };
  EXPECT_EQ (endingTop (regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.001)), 8);
  EXPECT_EQ (endingTop (regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.0001)), 0);
}

TEST (RegionOutline, RefusesInconsistentArguments)
{
  SquareScene scene;
  EXPECT_EQ (regionOutline (scene.grid, std::vector<int> (3, 0), 0, scene.members, 0.01, 0.001).points.cols (), 0);
  EXPECT_EQ (regionOutline (scene.grid, scene.owner, 0, scene.members, 0.0, 0.0).points.cols (), 0);
  EXPECT_EQ (regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.02).points.cols (), 0);
  EXPECT_EQ (regionOutline (scene.grid, scene.owner, 0, scene.members, 0.01, 0.001, 0).points.cols (), 0);
  // Members not in the region, or out of range, are skipped.
  std::vector<int> members = scene.members;
  members.push_back (-5);
  members.push_back (100000);
  members.push_back (0);
  EXPECT_EQ (regionOutline (scene.grid, scene.owner, 0, members, 0.01, 0.001).points.cols (), 28);
}

TEST (SilhouettePrior, LimitsAreThePointsExtentWithTheMarginOnEndingSides)
{
  Eigen::Matrix3Xd points;
  PartOutline outline;
  boxFace (points, outline);
  const SilhouettePrior prior (points, Eigen::Vector3d::Zero (), outline, 0.1, 1.0);
  ASSERT_TRUE (prior.active ());
  // The major direction is x (0.4 long), the minor y.
  EXPECT_NEAR (std::abs (prior.across (0).x ()), 1.0, 1e-9);
  EXPECT_NEAR (std::abs (prior.across (1).y ()), 1.0, 1e-9);
  for (int j = 0; j < 2; ++j)
  {
    EXPECT_TRUE (prior.constrained (j, true));
    EXPECT_TRUE (prior.constrained (j, false));
    const double half = j == 0 ? 0.2 : 0.1;
    EXPECT_NEAR (prior.upperLimit (j) - prior.lowerLimit (j), 2.0 * half * 1.1, 0.02 * half);
  }
  // The box behind its face: within the limits costs nothing; twice as wide pays for the excess on both sides.
  const Superquadric inside (Eigen::Vector3d (0.2, 0.1, 0.05), 0.1, 0.1, Eigen::Vector3d (0.0, 0.0, 2.05),
                             Eigen::Matrix3d::Identity ());
  EXPECT_EQ (prior.squaredCost (inside, 800.0), 0.0);
  const Superquadric wide (Eigen::Vector3d (0.4, 0.1, 0.05), 0.1, 0.1, Eigen::Vector3d (0.0, 0.0, 2.05),
                           Eigen::Matrix3d::Identity ());
  const double excess = 2.0 * (0.4 - 0.22);
  EXPECT_NEAR (prior.squaredCost (wide, 800.0), 800.0 * excess * excess, 0.05 * 800.0 * excess * excess);
}

TEST (SilhouettePrior, SaysNothingWhereThePartMayGoOnUnseen)
{
  Eigen::Matrix3Xd points;
  PartOutline outline;
  boxFace (points, outline);
  // The right end (x = 0.2) covered by something nearer: that side is open, the others stay.
  for (Eigen::Index i = 0; i < outline.points.cols (); ++i)
    if (outline.points (0, i) > 0.15)
      outline.ends[static_cast<std::size_t> (i)] = 0;
  const SilhouettePrior prior (points, Eigen::Vector3d::Zero (), outline, 0.1, 1.0);
  ASSERT_TRUE (prior.active ());
  const bool positive_is_right = prior.across (0).x () > 0.0;
  EXPECT_FALSE (prior.constrained (0, positive_is_right));
  EXPECT_TRUE (prior.constrained (0, !positive_is_right));
  // Longer to the right costs nothing.
  const Superquadric longer (Eigen::Vector3d (0.35, 0.1, 0.05), 0.1, 0.1, Eigen::Vector3d (0.15, 0.0, 2.05),
                             Eigen::Matrix3d::Identity ());
  EXPECT_EQ (prior.squaredCost (longer, 800.0), 0.0);
  // No ending outline, no weight, no outline, too few points: inactive.
  std::fill (outline.ends.begin (), outline.ends.end (), 0);
  EXPECT_FALSE (SilhouettePrior (points, Eigen::Vector3d::Zero (), outline, 0.1, 1.0).active ());
  boxFace (points, outline);
  EXPECT_FALSE (SilhouettePrior (points, Eigen::Vector3d::Zero (), outline, 0.1, 0.0).active ());
  EXPECT_FALSE (SilhouettePrior (points, Eigen::Vector3d::Zero (), PartOutline (), 0.1, 1.0).active ());
  EXPECT_FALSE (SilhouettePrior (points.leftCols (2), Eigen::Vector3d::Zero (), outline, 0.1, 1.0).active ());
  EXPECT_FALSE (SilhouettePrior (points, points.rowwise ().mean (), outline, 0.1, 1.0).active ());
  outline.ends.pop_back ();
  EXPECT_FALSE (SilhouettePrior (points, Eigen::Vector3d::Zero (), outline, 0.1, 1.0).active ());
  EXPECT_EQ (SilhouettePrior ().residual (0, longer, 100.0), 0.0);
}

TEST (SilhouettePrior, GradientMatchesFiniteDifferences)
{
  Eigen::Matrix3Xd points;
  PartOutline outline;
  boxFace (points, outline);
  const SilhouettePrior prior (points, Eigen::Vector3d::Zero (), outline, 0.1, 0.7);
  const Superquadric model (Eigen::Vector3d (0.3, 0.15, 0.12), 0.4, 0.9, Eigen::Vector3d (0.03, -0.02, 2.1),
                            rotationFromEulerZYZ (Eigen::Vector3d (0.2, 0.5, -0.4)));
  for (int j = 0; j < SilhouettePrior::kDirections; ++j)
  {
    Superquadric::ParameterVector gradient;
    const double r = prior.residual (j, model, 800.0, &gradient);
    ASSERT_GT (r, 0.0) << "direction " << j;
    const double h = 1e-7;
    for (int k = 0; k < 3; ++k)
    {
      Superquadric moved = model;
      Eigen::Vector3d size = model.getSize ();
      size[k] += h;
      moved.setSize (size);
      EXPECT_NEAR ((prior.residual (j, moved, 800.0) - r) / h, gradient[k], 1e-4 * std::max (1.0, std::abs (gradient[k])));
    }
    for (int k = 0; k < 3; ++k)
    {
      Superquadric moved = model;
      Eigen::Vector3d t = model.getTranslation ();
      t[k] += h;
      moved.setTranslation (t);
      EXPECT_NEAR ((prior.residual (j, moved, 800.0) - r) / h, gradient[5 + k],
                   1e-4 * std::max (1.0, std::abs (gradient[5 + k])));
    }
    for (int k = 0; k < 3; ++k)
    {
      Superquadric moved = model;
      moved.setRotation (model.getRotation () * Eigen::AngleAxisd (h, Eigen::Vector3d::Unit (k)).toRotationMatrix ());
      EXPECT_NEAR ((prior.residual (j, moved, 800.0) - r) / h, gradient[8 + k],
                   1e-4 * std::max (1.0, std::abs (gradient[8 + k])));
    }
    EXPECT_EQ (gradient[3], 0.0);
    EXPECT_EQ (gradient[4], 0.0);
  }
}

TEST (SilhouettePrior, FitOptionsAreValidated)
{
  Eigen::Matrix3Xd points;
  PartOutline outline;
  limbSurface (points, outline);
  FitOptions options = SuperquadricFitter ().getOptions ();
  options.cost = FitCost::APPROXIMATE_DISTANCE;
  options.outline = outline;
  options.silhouette_prior_weight = -1.0;
  FitResult result = SuperquadricFitter (options).fit (points);
  EXPECT_FALSE (result.success);
  EXPECT_NE (result.message.find ("silhouette"), std::string::npos) << result.message;
  options.silhouette_prior_weight = 1.0;
  options.silhouette_margin = -0.1;
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  options.silhouette_margin = 0.1;
  options.outline.ends.pop_back ();
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  options.outline = outline;
  options.outline.points (0, 0) = std::nan ("");
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  options.outline = outline;
  EXPECT_TRUE (SuperquadricFitter (options).fit (points).success);

  SuperquadricFamily family;
  family.setSilhouettePriorWeight (-1.0);
  EXPECT_EQ (family.getSilhouettePriorWeight (), SuperquadricFamily::kDefaultSilhouettePriorWeight);
  family.setSilhouetteMargin (std::nan (""));
  EXPECT_EQ (family.getSilhouetteMargin (), SuperquadricFamily::kDefaultSilhouetteMargin);
  family.setSilhouettePriorWeight (0.5);
  family.setSilhouetteMargin (0.2);
  EXPECT_EQ (family.getSilhouettePriorWeight (), 0.5);
  EXPECT_EQ (family.getSilhouetteMargin (), 0.2);
}

TEST (SilhouettePrior, KeepsTheFigurinesSegmentedPartsAboutTheirSize)
{
  // The bundled realistic figurine scene (data/scenes/figurines_realistic.json: two figurines, an H object and a box
  // on a table; parts tapered, bent and bumped, 0.2 mm noise, projector shadows), segmented by recover-and-select
  // with the default parameters, with and without the silhouette prior and the free-space term in the parts' final
  // fits (both off by default). The labels are the same; the superquadric of each part correctly detected (its
  // region and a true part overlap by 80% both ways) is compared with the true part's.
  const ScanResult scan = renderSceneFile (sourceDir () + "/data/scenes/figurines_realistic.json");
  ASSERT_GT (scan.cloud.size (), 0u);
  const OrganizedPoints grid = organizedPoints (scan);
  std::map<std::uint32_t, std::size_t> true_pixels;
  for (std::size_t i = 0; i < scan.cloud.size (); ++i)
    if (grid.valid[i])
      ++true_pixels[scan.cloud[i].label];
  std::string error;
  std::map<std::uint32_t, Superquadric> truth;
  for (const SuperquadricPart &part : scan.parts)
    truth[part.label] = part.model;
  auto with_views = std::make_shared<SuperquadricFamily> ();
  with_views->setSilhouettePriorWeight (1.0);
  with_views->setFreeSpaceWeight (1.0);
  RecoverAndSelectResult result[2];
  for (int p = 0; p < 2; ++p)
  {
    const std::vector<std::shared_ptr<const PartModelFamily>> families {
        std::make_shared<PlaneFamily> (),
        p ? std::shared_ptr<const PartModelFamily> (with_views) : std::make_shared<SuperquadricFamily> ()};
    ASSERT_TRUE (recoverAndSelect (grid, families, RecoverAndSelectParameters (), result[p], error)) << error;
  }
  ASSERT_EQ (result[0].labels, result[1].labels);
  std::vector<double> volume[2];
  int oversized[2] = {0, 0}, undersized[2] = {0, 0};
  for (std::size_t k = 0; k < result[0].parts.size (); ++k)
  {
    std::map<std::uint32_t, std::size_t> overlap;
    for (const int idx : result[0].parts[k].indices)
      ++overlap[scan.cloud[static_cast<std::size_t> (idx)].label];
    const auto best = std::max_element (overlap.begin (), overlap.end (),
                                        [] (const auto &a, const auto &b) { return a.second < b.second; });
    const std::size_t region = result[0].parts[k].indices.size ();
    if (best == overlap.end () || !truth.count (best->first) || truth[best->first].getSize ().minCoeff () <= 0.0 ||
        best->second < 0.8 * region || best->second < 0.8 * true_pixels[best->first])
      continue;
    for (int p = 0; p < 2; ++p)
    {
      const SuperquadricPart part = result[p].parts[k].model->toPart ();
      if (result[p].parts[k].model->type () != PartModelType::SUPERQUADRIC)
        break;
      const double ratio = part.model.volume () / truth[best->first].volume ();
      volume[p].push_back (ratio);
      oversized[p] += ratio > 2.0;
      undersized[p] += ratio < 0.5;
    }
  }
  ASSERT_EQ (volume[0].size (), volume[1].size ());
  ASSERT_GE (volume[0].size (), 10u);
  auto median = [] (std::vector<double> v) {
    std::sort (v.begin (), v.end ());
    return v[v.size () / 2];
  };
  std::cout << "  " << volume[0].size () << " parts, volume / true: median " << median (volume[0])
            << " without, " << median (volume[1]) << " with; over 2 times: " << oversized[0] << " and "
            << oversized[1] << "; under half: " << undersized[0] << " and " << undersized[1] << "\n";
  EXPECT_LT (oversized[1], oversized[0]);
  EXPECT_LT (std::abs (std::log (median (volume[1]))), std::abs (std::log (median (volume[0]))));
  EXPECT_LE (undersized[1], undersized[0] + 1);
}

TEST (SeenFreeSpace, PointsLieAlongTheRaysBesideTheRegionInFrontOfWhatTheySaw)
{
  SquareScene scene;
  SeenFreeSpaceOptions options;
  options.tolerance = 0.001;
  const Eigen::Matrix3Xd free = seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options);
  ASSERT_GT (free.cols (), 0);
  EXPECT_LE (free.cols (), options.max_points);
  for (Eigen::Index i = 0; i < free.cols (); ++i)
  {
    const Eigen::Vector3d p = free.col (i);
    // On the ray of a pixel outside the square (pixel rays: angle (u - 8) mm per metre), at most 3 pixels away,
    // in front of the wall by the tolerance.
    const double u = p.x () / p.z () * 1000.0 + 8.0, v = p.y () / p.z () * 1000.0 + 8.0;
    EXPECT_FALSE (u > 3.5 && u < 11.5 && v > 3.5 && v < 11.5) << u << " " << v;
    EXPECT_TRUE (u > 0.5 && u < 14.5 && v > 0.5 && v < 14.5) << u << " " << v;
    EXPECT_LT (p.norm (), 2.0 * std::sqrt (1.0 + 2.0 * std::pow (0.007, 2)) - options.tolerance + 1e-9);
  }
  // A nearer occluder left of the square: the free space on its rays lies in front of it, out of the square's
  // depth range, so none is returned there (the rays beside it, onto the wall, still give some); a shadow all
  // around: nothing at all.
  for (int v = 0; v < 16; ++v)
    scene.grid.points[v * 16 + 3].z () = 0.5;
  const Eigen::Matrix3Xd occluded = seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options);
  ASSERT_GT (occluded.cols (), 0);
  for (Eigen::Index i = 0; i < occluded.cols (); ++i)
    EXPECT_GT (std::abs (occluded (0, i) / occluded (2, i) * 1000.0 + 8.0 - 3.0), 0.5);
  for (int k = 0; k < 256; ++k)
    if (scene.owner[k] != 0)
      scene.grid.valid[k] = 0;
  EXPECT_EQ (seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options).cols (), 0);
}

TEST (SeenFreeSpace, RefusesInconsistentArguments)
{
  SquareScene scene;
  SeenFreeSpaceOptions options;
  EXPECT_EQ (seenFreeSpace (scene.grid, std::vector<int> (5, 0), 0, scene.members, options).cols (), 0);
  EXPECT_EQ (seenFreeSpace (scene.grid, scene.owner, 0, {1, 2}, options).cols (), 0); // not the region's pixels
  options.rings = 0;
  EXPECT_EQ (seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options).cols (), 0);
  options.rings = 3;
  options.tolerance = std::nan ("");
  EXPECT_EQ (seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options).cols (), 0);
  options.tolerance = 0.0;
  options.max_points = 10;
  EXPECT_EQ (seenFreeSpace (scene.grid, scene.owner, 0, scene.members, options).cols (), 10);
}

TEST (SeenFreeSpace, FitTermChangesNothingWhenNoFreePointIsInsideAndIsValidated)
{
  Eigen::Matrix3Xd points;
  PartOutline outline;
  limbSurface (points, outline);
  FitOptions options = SuperquadricFitter ().getOptions ();
  options.cost = FitCost::APPROXIMATE_DISTANCE;
  const FitResult plain = SuperquadricFitter (options).fit (points);
  ASSERT_TRUE (plain.success);
  // Free space far from any solid that fits the face: in front of the sensor's other side.
  options.free_space_weight = 1.0;
  options.free_space = Eigen::Matrix3Xd::Constant (3, 50, -5.0);
  const FitResult same = SuperquadricFitter (options).fit (points);
  ASSERT_TRUE (same.success);
  EXPECT_EQ (same.model.getSize (), plain.model.getSize ());
  EXPECT_EQ (same.model.getTranslation (), plain.model.getTranslation ());
  options.free_space_weight = -1.0;
  FitResult bad = SuperquadricFitter (options).fit (points);
  EXPECT_FALSE (bad.success);
  EXPECT_NE (bad.message.find ("free_space"), std::string::npos) << bad.message;
  options.free_space_weight = 1.0;
  options.free_space_margin = -1.0;
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  options.free_space_margin = 0.0;
  options.free_space (1, 3) = std::nan ("");
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  SuperquadricFamily family;
  family.setFreeSpaceWeight (2e6);
  EXPECT_EQ (family.getFreeSpaceWeight (), SuperquadricFamily::kDefaultFreeSpaceWeight);
  family.setFreeSpaceWeight (0.5);
  EXPECT_EQ (family.getFreeSpaceWeight (), 0.5);
}

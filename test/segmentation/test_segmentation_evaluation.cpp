/*
 * Segmentation evaluation with the Hoover et al. (1996) metrics: hand-made label images for each class, the
 * tolerance boundaries, ignored labels and small regions, invalid input, and a real labelled scan.
 */
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/segmentation/part_shape_evaluation.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "test_paths.h"

using pcl::superquadric::test::sourceDir;

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace sq = pcl::superquadric;

namespace
{

/** A label image built from runs: append (gt label, machine label, count). */
struct Images
{
  std::vector<std::uint32_t> gt, machine;
  Images &
  add (std::uint32_t g, std::uint32_t m, std::size_t count)
  {
    gt.insert (gt.end (), count, g);
    machine.insert (machine.end (), count, m);
    return *this;
  }
};

sq::HooverResult
evaluate (const Images &im, sq::HooverOptions options = {})
{
  sq::HooverResult r;
  std::string error;
  EXPECT_TRUE (sq::evaluateSegmentation (im.gt, im.machine, options, r, error)) << error;
  return r;
}

/** Every region is in exactly one class, and the counts agree with the per-region classes. */
void
expectConsistent (const sq::HooverResult &r)
{
  ASSERT_EQ (r.gt.size (), r.gt_regions);
  ASSERT_EQ (r.machine.size (), r.machine_regions);
  std::map<sq::HooverClass, std::size_t> g, m;
  for (const auto &x : r.gt)
    ++g[x.classification];
  for (const auto &x : r.machine)
    ++m[x.classification];
  EXPECT_EQ (g[sq::HooverClass::CORRECT], r.correct);
  EXPECT_EQ (m[sq::HooverClass::CORRECT], r.correct);
  EXPECT_EQ (g[sq::HooverClass::OVER_SEGMENTED], r.over);
  EXPECT_EQ (m[sq::HooverClass::UNDER_SEGMENTED], r.under);
  EXPECT_EQ (g[sq::HooverClass::MISSED], r.missed);
  EXPECT_EQ (m[sq::HooverClass::NOISE], r.noise);
  EXPECT_EQ (g[sq::HooverClass::NOISE], 0u);
  EXPECT_EQ (m[sq::HooverClass::MISSED], 0u);
  // Each machine region of an over-segmentation names its ground-truth region and is named back.
  for (const auto &x : r.gt)
    for (std::uint32_t label : x.matched)
    {
      const auto it = std::find_if (r.machine.begin (), r.machine.end (),
                                    [label] (const sq::HooverRegion &y) { return y.label == label; });
      ASSERT_NE (it, r.machine.end ());
      EXPECT_EQ (it->classification, x.classification);
      EXPECT_NE (std::find (it->matched.begin (), it->matched.end (), x.label), it->matched.end ());
    }
}

const sq::HooverRegion &
gtRegion (const sq::HooverResult &r, std::uint32_t label)
{
  for (const auto &x : r.gt)
    if (x.label == label)
      return x;
  ADD_FAILURE () << "no ground-truth region " << label;
  static sq::HooverRegion none;
  return none;
}

const sq::HooverRegion &
machineRegion (const sq::HooverResult &r, std::uint32_t label)
{
  for (const auto &x : r.machine)
    if (x.label == label)
      return x;
  ADD_FAILURE () << "no machine region " << label;
  static sq::HooverRegion none;
  return none;
}
} // namespace

TEST (HooverEvaluation, PerfectMatchIsAllCorrect)
{
  Images im;
  im.add (0, 0, 500).add (1, 10, 200).add (2, 20, 300).add (3, 30, 150).add (0, 0, 100);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.gt_regions, 3u);
  EXPECT_EQ (r.machine_regions, 3u);
  EXPECT_EQ (r.correct, 3u);
  EXPECT_EQ (r.over + r.under + r.missed + r.noise, 0u);
  EXPECT_DOUBLE_EQ (r.correct_fraction, 1.0);
  EXPECT_EQ (gtRegion (r, 2).matched, std::vector<std::uint32_t> {20});
  EXPECT_EQ (gtRegion (r, 2).size, 300u);
  EXPECT_EQ (machineRegion (r, 30).matched, std::vector<std::uint32_t> {3});
  EXPECT_EQ (r.pixels, 650u);
  EXPECT_EQ (r.ignored_pixels, 600u);
  EXPECT_EQ (r.summary (), "hoover T=0.80: gt 3, machine 3, correct 3, over 0, under 0, missed 0, noise 0");
}

TEST (HooverEvaluation, SplitRegionIsOverSegmented)
{
  Images im;
  im.add (1, 5, 200).add (1, 6, 200).add (2, 7, 300);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.over, 1u);
  EXPECT_EQ (r.correct, 1u);
  EXPECT_EQ (r.under + r.missed + r.noise, 0u);
  EXPECT_EQ (gtRegion (r, 1).classification, sq::HooverClass::OVER_SEGMENTED);
  EXPECT_EQ (gtRegion (r, 1).matched, (std::vector<std::uint32_t> {5, 6}));
  EXPECT_EQ (machineRegion (r, 5).classification, sq::HooverClass::OVER_SEGMENTED);
  EXPECT_EQ (machineRegion (r, 6).matched, std::vector<std::uint32_t> {1});
}

TEST (HooverEvaluation, MergedRegionsAreUnderSegmented)
{
  Images im;
  im.add (1, 7, 200).add (2, 7, 250).add (3, 8, 300);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.under, 1u);
  EXPECT_EQ (r.correct, 1u);
  EXPECT_EQ (r.over + r.missed + r.noise, 0u);
  EXPECT_EQ (machineRegion (r, 7).classification, sq::HooverClass::UNDER_SEGMENTED);
  EXPECT_EQ (machineRegion (r, 7).matched, (std::vector<std::uint32_t> {1, 2}));
  EXPECT_EQ (gtRegion (r, 2).classification, sq::HooverClass::UNDER_SEGMENTED);
  EXPECT_EQ (gtRegion (r, 2).matched, std::vector<std::uint32_t> {7});
}

TEST (HooverEvaluation, SmallRegionMergedIntoBigOneIsCorrectPlusMissed)
{
  // Under-segmentation needs sum O >= T P_m for the merged parts only when no correct detection claims them:
  // a big region absorbing a small one (< (1 - T) of it) is still a correct detection, the small one missed.
  Images im;
  im.add (1, 7, 1000).add (2, 7, 150);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.correct, 1u);
  EXPECT_EQ (r.missed, 1u);
  EXPECT_EQ (r.under, 0u);
  EXPECT_EQ (gtRegion (r, 2).classification, sq::HooverClass::MISSED);
}

TEST (HooverEvaluation, UncoveredRegionIsMissed)
{
  Images im;
  im.add (1, 5, 300).add (2, 0, 200);
  // A region scattered over machine regions that belong elsewhere is missed too.
  im.add (3, 6, 400).add (4, 6, 50).add (4, 7, 50).add (4, 0, 100).add (5, 7, 400);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.gt_regions, 5u);
  EXPECT_EQ (r.correct, 3u);
  EXPECT_EQ (r.missed, 2u);
  EXPECT_EQ (r.noise, 0u);
  EXPECT_EQ (gtRegion (r, 2).classification, sq::HooverClass::MISSED);
  EXPECT_TRUE (gtRegion (r, 2).matched.empty ());
  EXPECT_EQ (gtRegion (r, 4).classification, sq::HooverClass::MISSED);
  EXPECT_EQ (r.unassigned_pixels, 300u);
}

TEST (HooverEvaluation, SpuriousRegionIsNoise)
{
  Images im;
  im.add (1, 1, 950).add (1, 9, 50).add (2, 2, 950).add (2, 9, 50);
  // And one that lies inside a correctly detected region: not reused for an over-segmentation.
  im.add (3, 3, 900).add (3, 4, 100);
  const sq::HooverResult r = evaluate (im);
  expectConsistent (r);
  EXPECT_EQ (r.correct, 3u);
  EXPECT_EQ (r.noise, 2u);
  EXPECT_EQ (r.over + r.under + r.missed, 0u);
  EXPECT_EQ (machineRegion (r, 9).classification, sq::HooverClass::NOISE);
  EXPECT_EQ (machineRegion (r, 4).classification, sq::HooverClass::NOISE);
  EXPECT_TRUE (machineRegion (r, 9).matched.empty ());
}

TEST (HooverEvaluation, CorrectDetectionToleranceBoundary)
{
  // GT region of 100 pixels, 80 of them in machine region 5 (the rest unassigned): O / P_n = 0.8 exactly.
  Images im;
  im.add (1, 5, 80).add (1, 0, 20);
  sq::HooverOptions o;
  o.min_region_size = 0; // the regions here are small
  o.tolerance = 0.8;
  EXPECT_EQ (evaluate (im, o).correct, 1u);
  o.tolerance = 0.79;
  EXPECT_EQ (evaluate (im, o).correct, 1u);
  o.tolerance = 0.81;
  const sq::HooverResult r = evaluate (im, o);
  expectConsistent (r);
  EXPECT_EQ (r.correct, 0u);
  EXPECT_EQ (r.missed, 1u);
  EXPECT_EQ (r.noise, 1u);

  // The machine side: region 5 has 100 pixels, 80 in GT region 1 (of 80), 20 in GT region 2 (of 400).
  Images side;
  side.add (1, 5, 80).add (2, 5, 20).add (2, 6, 380);
  o.tolerance = 0.8;
  EXPECT_EQ (evaluate (side, o).correct, 2u);
  o.tolerance = 0.801;
  const sq::HooverResult s = evaluate (side, o);
  expectConsistent (s);
  EXPECT_EQ (s.correct, 1u); // 2 <-> 6 only (380 >= 0.801 * 400 and of 380)
  EXPECT_EQ (s.missed, 1u);
  EXPECT_EQ (s.noise, 1u);
}

TEST (HooverEvaluation, OverAndUnderSegmentationToleranceBoundary)
{
  // Over: GT 1 (100 px) = 40 in m5 + 40 in m6 + 20 unassigned: sum / P_n = 0.8.
  Images over;
  over.add (1, 5, 40).add (1, 6, 40).add (1, 0, 20);
  sq::HooverOptions o;
  o.min_region_size = 0; // the regions here are small
  o.tolerance = 0.8;
  EXPECT_EQ (evaluate (over, o).over, 1u);
  o.tolerance = 0.85;
  sq::HooverResult r = evaluate (over, o);
  expectConsistent (r);
  EXPECT_EQ (r.over, 0u);
  EXPECT_EQ (r.missed, 1u);
  EXPECT_EQ (r.noise, 2u);

  // Over, machine side: m6 has 40 px in GT 1 and 10 px in GT 2 (of 500): O / P_m = 0.8.
  Images over_m;
  over_m.add (1, 5, 60).add (1, 6, 40).add (2, 6, 10).add (2, 7, 490);
  o.tolerance = 0.8;
  r = evaluate (over_m, o);
  EXPECT_EQ (r.over, 1u);
  EXPECT_EQ (r.correct, 1u);
  o.tolerance = 0.81;
  r = evaluate (over_m, o);
  expectConsistent (r);
  EXPECT_EQ (r.over, 0u);
  EXPECT_EQ (r.correct, 1u);
  EXPECT_EQ (r.missed, 1u);

  // Under: m7 (100 px) = 40 of GT 1 + 40 of GT 2 + 20 of GT 3 (of 500): sum / P_m = 0.8.
  Images under;
  under.add (1, 7, 40).add (2, 7, 40).add (3, 7, 20).add (3, 8, 480);
  o.tolerance = 0.8;
  r = evaluate (under, o);
  EXPECT_EQ (r.under, 1u);
  EXPECT_EQ (r.correct, 1u);
  o.tolerance = 0.85;
  r = evaluate (under, o);
  expectConsistent (r);
  EXPECT_EQ (r.under, 0u);
  EXPECT_EQ (r.missed, 2u);
  EXPECT_EQ (r.noise, 1u);

  // Under, ground-truth side: GT 2 (50 px) has 40 in m7: O / P_n = 0.8.
  Images under_n;
  under_n.add (1, 7, 50).add (2, 7, 40).add (2, 0, 10);
  o.tolerance = 0.8;
  EXPECT_EQ (evaluate (under_n, o).under, 1u);
  o.tolerance = 0.81;
  r = evaluate (under_n, o);
  expectConsistent (r);
  EXPECT_EQ (r.under, 0u);
  EXPECT_EQ (r.correct, 0u); // 50 < 0.81 * 90
  EXPECT_EQ (r.missed, 2u);
  EXPECT_EQ (r.noise, 1u);
}

TEST (HooverEvaluation, IgnoredLabelsAndSmallRegionsAreExcluded)
{
  Images im;
  im.add (0, 9, 5000).add (1, 1, 300).add (255, 1, 400).add (2, 2, 50).add (2, 1, 20).add (3, 3, 200);
  sq::HooverOptions o;
  o.ignore_labels = {0, 255};
  o.min_region_size = 100;
  sq::HooverResult r = evaluate (im, o);
  expectConsistent (r);
  // Region 2 (70 px) is too small: its pixels are dropped, so machine region 2 is gone and 1 stays clean.
  EXPECT_EQ (r.gt_regions, 2u);
  EXPECT_EQ (r.small_gt_regions, 1u);
  EXPECT_EQ (r.machine_regions, 2u);
  EXPECT_EQ (r.correct, 2u);
  EXPECT_EQ (r.noise + r.missed, 0u);
  EXPECT_EQ (r.pixels, 500u);
  EXPECT_EQ (r.ignored_pixels, 5470u);
  EXPECT_EQ (machineRegion (r, 1).size, 300u);

  // Keep the small region: 2 <-> 2 is not a correct detection (50 < 0.8 * 70), so region 2 is missed and
  // machine region 2 is noise; machine region 1 (300 of its 320 pixels in region 1) stays correct.
  o.min_region_size = 0;
  r = evaluate (im, o);
  expectConsistent (r);
  EXPECT_EQ (r.gt_regions, 3u);
  EXPECT_EQ (r.correct, 2u);
  EXPECT_EQ (r.missed, 1u);
  EXPECT_EQ (r.noise, 1u);

  // Without ignoring 255, region 255 (400 px) merges with region 1 in machine region 1: an under-segmentation.
  o.ignore_labels = {0};
  o.min_region_size = 100;
  r = evaluate (im, o);
  expectConsistent (r);
  EXPECT_EQ (r.under, 1u);
  EXPECT_EQ (machineRegion (r, 1).matched, (std::vector<std::uint32_t> {1, 255}));

  // Ignoring nothing: label 0 is a region like any other.
  o.ignore_labels.clear ();
  r = evaluate (im, o);
  expectConsistent (r);
  EXPECT_EQ (gtRegion (r, 0).classification, sq::HooverClass::CORRECT);
}

TEST (HooverEvaluation, LabelMapMergesParts)
{
  Images im;
  im.add (11, 1, 200).add (12, 1, 200).add (21, 2, 300).add (5, 3, 300);
  sq::HooverOptions o;
  sq::HooverResult r = evaluate (im, o);
  EXPECT_EQ (r.under, 1u);
  EXPECT_EQ (r.correct, 2u);
  o.gt_label_map = [] (std::uint32_t l) { return l / 10; };
  r = evaluate (im, o);
  expectConsistent (r);
  EXPECT_EQ (r.under, 0u);
  EXPECT_EQ (r.correct, 3u); // ignore_labels apply to the raw labels: mapped 0 is a region
  EXPECT_EQ (gtRegion (r, 1).size, 400u);
  EXPECT_EQ (gtRegion (r, 1).matched, std::vector<std::uint32_t> {1});
}

TEST (HooverEvaluation, InvalidInput)
{
  sq::HooverResult r;
  std::string error;
  const sq::HooverOptions o;
  using Labels = std::vector<std::uint32_t>;
  EXPECT_FALSE (sq::evaluateSegmentation (Labels {1, 1, 2}, Labels {1, 1}, o, r, error));
  EXPECT_NE (error.find ("size"), std::string::npos) << error;
  for (double t : {0.5, 0.3, 1.01, -1.0, std::nan ("")})
  {
    sq::HooverOptions bad;
    bad.tolerance = t;
    error.clear ();
    EXPECT_FALSE (sq::evaluateSegmentation (Labels {1, 1}, Labels {1, 1}, bad, r, error)) << t;
    EXPECT_FALSE (error.empty ());
  }
  sq::HooverOptions one;
  one.tolerance = 1.0;
  one.min_region_size = 0;
  EXPECT_TRUE (sq::evaluateSegmentation (Labels {1, 1, 2}, Labels {4, 4, 5}, one, r, error)) << error;
  EXPECT_EQ (r.correct, 2u);
  // Empty images are valid and empty.
  EXPECT_TRUE (sq::evaluateSegmentation (Labels {}, Labels {}, o, r, error)) << error;
  EXPECT_EQ (r.gt_regions + r.machine_regions, 0u);
  EXPECT_EQ (r.correct_fraction, 0.0);
}

TEST (HooverEvaluation, CloudConvenience)
{
  pcl::PointCloud<pcl::PointXYZL> gt, seg;
  gt.width = seg.width = 20;
  gt.height = seg.height = 10;
  gt.resize (200);
  seg.resize (200);
  for (std::size_t i = 0; i < 200; ++i)
  {
    gt[i].label = i < 100 ? 1 : 2;
    seg[i].label = i < 100 ? 7 : (i < 150 ? 8 : 9);
  }
  sq::HooverOptions o;
  o.min_region_size = 10;
  sq::HooverResult r;
  std::string error;
  ASSERT_TRUE (sq::evaluateSegmentation (gt, seg, o, r, error)) << error;
  EXPECT_EQ (r.correct, 1u);
  EXPECT_EQ (r.over, 1u);

  pcl::PCLPointCloud2 a, b;
  pcl::toPCLPointCloud2 (gt, a);
  pcl::toPCLPointCloud2 (seg, b);
  sq::HooverResult r2;
  ASSERT_TRUE (sq::evaluateSegmentation (a, b, o, r2, error)) << error;
  EXPECT_EQ (r2.summary (), r.summary ());

  // Different width x height, same point count: an error.
  pcl::PointCloud<pcl::PointXYZL> reshaped = seg;
  reshaped.width = 10;
  reshaped.height = 20;
  EXPECT_FALSE (sq::evaluateSegmentation (gt, reshaped, o, r, error));
  pcl::toPCLPointCloud2 (reshaped, b);
  error.clear ();
  EXPECT_FALSE (sq::evaluateSegmentation (a, b, o, r, error));
  EXPECT_NE (error.find ("size"), std::string::npos) << error;

  // No label field.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.width = 20;
  xyz.height = 10;
  xyz.resize (200);
  pcl::toPCLPointCloud2 (xyz, b);
  error.clear ();
  EXPECT_FALSE (sq::evaluateSegmentation (a, b, o, r, error));
  EXPECT_NE (error.find ("label"), std::string::npos) << error;

  // A float label field with integer values is read; a fractional one is not.
  pcl::PointCloud<pcl::PointXYZI> fl;
  fl.width = 4;
  fl.height = 1;
  fl.resize (4);
  for (std::size_t i = 0; i < 4; ++i)
    fl[i].intensity = static_cast<float> (i);
  pcl::toPCLPointCloud2 (fl, b);
  std::vector<std::uint32_t> labels;
  ASSERT_TRUE (sq::extractLabels (b, labels, error, "intensity")) << error;
  EXPECT_EQ (labels, (std::vector<std::uint32_t> {0, 1, 2, 3}));
  fl[2].intensity = 1.5f;
  pcl::toPCLPointCloud2 (fl, b);
  EXPECT_FALSE (sq::extractLabels (b, labels, error, "intensity"));
}

namespace
{
bool
loadScan (pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  const std::string path = sourceDir () + "/data/scans/complex_scene02.pcd";
  struct stat st {};
  if (::stat (path.c_str (), &st) != 0)
    return false;
  return pcl::io::loadPCDFile (path, cloud) == 0;
}

/** The two largest ground-truth regions of similar size, for merging. */
std::pair<std::uint32_t, std::uint32_t>
twoSimilarRegions (const sq::HooverResult &r)
{
  std::vector<sq::HooverRegion> by_size = r.gt;
  std::sort (by_size.begin (), by_size.end (),
             [] (const sq::HooverRegion &a, const sq::HooverRegion &b) { return a.size > b.size; });
  for (std::size_t i = 0; i + 1 < by_size.size (); ++i)
    if (by_size[i + 1].size * 4 > by_size[i].size)
      return {by_size[i].label, by_size[i + 1].label};
  return {0, 0};
}
} // namespace

TEST (HooverEvaluation, RealScanAgainstItself)
{
  pcl::PointCloud<pcl::PointXYZL> scan;
  if (!loadScan (scan))
    GTEST_SKIP () << "data/scans/complex_scene02.pcd not found";
  ASSERT_EQ (scan.width, 450u);
  ASSERT_EQ (scan.height, 450u);
  sq::HooverResult r;
  std::string error;
  ASSERT_TRUE (sq::evaluateSegmentation (scan, scan, sq::HooverOptions (), r, error)) << error;
  expectConsistent (r);
  EXPECT_GE (r.gt_regions, 10u);
  EXPECT_EQ (r.correct, r.gt_regions);
  EXPECT_EQ (r.machine_regions, r.gt_regions);
  EXPECT_EQ (r.over + r.under + r.missed + r.noise, 0u);
  EXPECT_DOUBLE_EQ (r.correct_fraction, 1.0);

  // Relabelling the machine regions changes nothing.
  pcl::PointCloud<pcl::PointXYZL> relabelled = scan;
  for (auto &p : relabelled)
    if (p.label != 0)
      p.label = p.label * 3 + 7;
  sq::HooverResult r2;
  ASSERT_TRUE (sq::evaluateSegmentation (scan, relabelled, sq::HooverOptions (), r2, error)) << error;
  EXPECT_EQ (r2.correct, r.gt_regions);
}

TEST (HooverEvaluation, RealScanWithTwoLabelsMerged)
{
  pcl::PointCloud<pcl::PointXYZL> scan;
  if (!loadScan (scan))
    GTEST_SKIP () << "data/scans/complex_scene02.pcd not found";
  sq::HooverResult self;
  std::string error;
  ASSERT_TRUE (sq::evaluateSegmentation (scan, scan, sq::HooverOptions (), self, error)) << error;
  const auto [a, b] = twoSimilarRegions (self);
  ASSERT_NE (a, 0u);

  pcl::PointCloud<pcl::PointXYZL> merged = scan;
  for (auto &p : merged)
    if (p.label == b)
      p.label = a;
  sq::HooverResult r;
  ASSERT_TRUE (sq::evaluateSegmentation (scan, merged, sq::HooverOptions (), r, error)) << error;
  expectConsistent (r);
  EXPECT_EQ (r.under, 1u);
  EXPECT_EQ (r.correct, self.gt_regions - 2);
  EXPECT_EQ (r.over + r.missed + r.noise, 0u);
  EXPECT_EQ (r.machine_regions, self.gt_regions - 1);
  EXPECT_EQ (machineRegion (r, a).classification, sq::HooverClass::UNDER_SEGMENTED);
  EXPECT_EQ (machineRegion (r, a).matched, (std::vector<std::uint32_t> {std::min (a, b), std::max (a, b)}));

  // Splitting one region in two halves (by point index) gives exactly one over-segmentation instead.
  pcl::PointCloud<pcl::PointXYZL> split = scan;
  std::size_t seen = 0;
  const std::size_t half = gtRegion (self, a).size / 2;
  for (auto &p : split)
    if (p.label == a && seen++ >= half)
      p.label = 999999999u;
  ASSERT_TRUE (sq::evaluateSegmentation (scan, split, sq::HooverOptions (), r, error)) << error;
  expectConsistent (r);
  EXPECT_EQ (r.over, 1u);
  EXPECT_EQ (r.correct, self.gt_regions - 1);
  EXPECT_EQ (r.under + r.missed + r.noise, 0u);
}

TEST (PartShapeEvaluation, ComparesTheSuperquadricsOfCorrectDetectionsOnly)
{
  // Ground truth 1, 2, 3; machine 10 detects 1 (twice its size along one axis), 20 detects 2 but is a plane,
  // 3 is split in two (over-segmented: not compared); 4 has no ground-truth part.
  Images im;
  im.add (1, 10, 300).add (2, 20, 300).add (3, 30, 200).add (3, 31, 200).add (4, 40, 300);
  const sq::HooverResult r = evaluate (im);
  ASSERT_EQ (r.correct, 3u);
  auto part = [] (std::uint32_t label, const Eigen::Vector3d &a, sq::PartModelType type) {
    sq::SuperquadricPart p;
    p.label = label;
    p.type = type;
    p.model = sq::Superquadric (a, 0.5, 1.0);
    return p;
  };
  const std::vector<sq::SuperquadricPart> gt {part (1, {2.0, 1.0, 3.0}, sq::PartModelType::SUPERQUADRIC),
                                              part (2, {1.0, 1.0, 1.0}, sq::PartModelType::SUPERQUADRIC),
                                              part (3, {1.0, 1.0, 1.0}, sq::PartModelType::SUPERQUADRIC)};
  const std::vector<sq::SuperquadricPart> machine {part (10, {1.0, 4.0, 3.0}, sq::PartModelType::SUPERQUADRIC),
                                                   part (20, {1.0, 1.0, 0.0}, sq::PartModelType::PLANE),
                                                   part (30, {1.0, 1.0, 1.0}, sq::PartModelType::SUPERQUADRIC),
                                                   part (40, {1.0, 1.0, 1.0}, sq::PartModelType::SUPERQUADRIC)};
  const std::vector<sq::PartShapeComparison> c = sq::comparePartShapes (r, gt, machine);
  ASSERT_EQ (c.size (), 1u);
  EXPECT_EQ (c[0].gt_label, 1u);
  EXPECT_EQ (c[0].machine_label, 10u);
  EXPECT_NEAR (c[0].volume_ratio, 2.0, 1e-12);
  EXPECT_TRUE (c[0].size_ratio.isApprox (Eigen::Vector3d (1.0, 1.5, 4.0 / 3.0))) << c[0].size_ratio.transpose (); // (1, 3, 4) / (1, 2, 3)
}

TEST (PartShapeEvaluation, QuantileIsTheNearestRank)
{
  EXPECT_EQ (sq::quantile ({}, 0.5), 0.0);
  EXPECT_EQ (sq::quantile ({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ (sq::quantile ({4.0, 1.0, 3.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ (sq::quantile ({4.0, 1.0, 3.0, 2.0}, 0.9), 4.0);
  EXPECT_EQ (sq::quantile ({4.0, 1.0, 3.0, 2.0}, 0.0), 1.0);
  EXPECT_EQ (sq::quantile ({5.0}, 2.0), 5.0);
}

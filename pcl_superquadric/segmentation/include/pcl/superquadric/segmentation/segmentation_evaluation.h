/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Segmentation evaluation with the region-correspondence metrics of
 *   A. Hoover, G. Jean-Baptiste, X. Jiang, P. J. Flynn, H. Bunke, D. B. Goldgof, K. Bowyer, D. W. Eggert,
 *   A. Fitzgibbon, R. B. Fisher: "An experimental comparison of range image segmentation algorithms",
 *   IEEE Transactions on Pattern Analysis and Machine Intelligence 18(7), 1996.
 */
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Options of the Hoover et al. (1996) evaluation. */
struct HooverOptions
{
  /** \brief Tolerance T of the region correspondences. Default 0.8; range (0.5, 1] (the paper reports curves for
    * 0.51 .. 0.95). */
  double tolerance = 0.8;
  /** \brief Ground-truth regions with fewer pixels than this (after dropping ignored pixels) are ignored: their
    * pixels are dropped from both segmentations, as if they were ignored labels. Default 100; 0 keeps every
    * region. */
  std::size_t min_region_size = 100;
  /** \brief Ground-truth labels that are not regions (background, table, ...): their pixels are dropped from both
    * segmentations. Compared with the raw ground-truth label, before \a gt_label_map. Default {0}. */
  std::vector<std::uint32_t> ignore_labels {0};
  /** \brief Optional mapping of the (not ignored) raw ground-truth labels to region labels, applied before regions
    * are formed, e.g. `[] (std::uint32_t l) { return l / 10; }` to merge the parts of an object labelled
    * object * 10 + part. Default empty: the identity. */
  std::function<std::uint32_t (std::uint32_t)> gt_label_map;
};

/** \brief Classification of a region (the paper's five classes). */
enum class HooverClass
{
  CORRECT,            ///< one-to-one correct detection
  OVER_SEGMENTED,     ///< a ground-truth region split into several machine regions
  UNDER_SEGMENTED,    ///< several ground-truth regions merged into one machine region
  MISSED,             ///< a ground-truth region in none of the above
  NOISE               ///< a machine region in none of the above
};

/** \brief "correct", "over", "under", "missed" or "noise". */
const char *
toString (HooverClass c);

/** \brief A classified region of either segmentation. */
struct HooverRegion
{
  std::uint32_t label = 0;          ///< region label (ground truth: after the label map)
  std::size_t size = 0;             ///< pixels counted (ignored pixels dropped)
  HooverClass classification = HooverClass::MISSED;
  /** \brief The regions of the other segmentation it corresponds with (sorted): for a ground-truth region, the machine
    * regions (one when correct, two or more when over-segmented, one when part of an under-segmentation); for a machine
    * region the ground-truth regions. Empty for missed and noise regions. */
  std::vector<std::uint32_t> matched;
};

/** \brief Result of evaluateSegmentation(). */
struct HooverResult
{
  double tolerance = 0.0;           ///< the tolerance T used
  std::size_t gt_regions = 0;       ///< ground-truth regions evaluated (not ignored, not too small)
  std::size_t machine_regions = 0;  ///< machine regions with at least one counted pixel
  std::size_t correct = 0;          ///< correct detections (instances = pairs)
  std::size_t over = 0;             ///< over-segmentation instances (one per split ground-truth region)
  std::size_t under = 0;            ///< under-segmentation instances (one per merging machine region)
  std::size_t missed = 0;           ///< missed ground-truth regions
  std::size_t noise = 0;            ///< noise machine regions
  std::size_t pixels = 0;           ///< pixels counted (neither ignored nor in a too small region)
  std::size_t ignored_pixels = 0;   ///< pixels dropped: ignored labels and too small ground-truth regions
  std::size_t small_gt_regions = 0; ///< ground-truth regions dropped for being smaller than min_region_size
  std::size_t unassigned_pixels = 0; ///< counted pixels with machine label 0 (unassigned)
  std::vector<HooverRegion> gt;     ///< ground-truth regions, by increasing label
  std::vector<HooverRegion> machine; ///< machine regions, by increasing label
  /** \brief correct / gt_regions (0 without ground-truth regions). */
  double correct_fraction = 0.0;

  /** \brief One line: "hoover T=0.80: gt 12, machine 15, correct 9, over 1, under 1, missed 1, noise 3". */
  std::string
  summary () const;
};

/** \brief Compares a machine segmentation with the ground truth using the Hoover et al. (1996) metrics.
  *
  * Both vectors give one label per pixel (same length, same order). Pixels whose ground-truth label is in
  * options.ignore_labels are dropped from both segmentations; so are the pixels of ground-truth regions smaller
  * than options.min_region_size. Machine label 0 means "unassigned": such pixels count in the ground-truth
  * region sizes but belong to no machine region.
  *
  * With O_mn the pixels in both machine region m and ground-truth region n, and P_m, P_n the region sizes, the
  * classifications are made in the paper's order, a region taking part in at most one:
  *  1. correct detection of (m, n): O_mn >= T P_m and O_mn >= T P_n;
  *  2. over-segmentation of n into the not yet classified m_1..m_x (x >= 2): O_{m_i n} >= T P_{m_i} for every i
  *     and sum_i O_{m_i n} >= T P_n (ground-truth regions by increasing label);
  *  3. under-segmentation of the not yet classified n_1..n_x (x >= 2) into m: O_{m n_i} >= T P_{n_i} for every i
  *     and sum_i O_{m n_i} >= T P_m (machine regions by increasing label);
  *  4. the remaining ground-truth regions are missed, the remaining machine regions noise.
  * Since T > 0.5, the candidate partners in each test are unique, so the result does not depend on the search
  * order except where over- and under-segmentation compete for a region (over-segmentation wins).
  *
  * \param[in] gt_labels ground-truth label per pixel
  * \param[in] machine_labels segmentation label per pixel (0 = unassigned)
  * \param[in] options tolerance, ignored labels, minimum region size, label map
  * \param[out] result counts and per-region classification
  * \param[out] error the reason on failure (sizes differ, tolerance outside (0.5, 1])
  * \return false on invalid input
  */
bool
evaluateSegmentation (const std::vector<std::uint32_t> &gt_labels, const std::vector<std::uint32_t> &machine_labels,
                      const HooverOptions &options, HooverResult &result, std::string &error);

/** \brief Reads the per-point integer field \a field (default "label"; any integer type, count 1) of a cloud.
  * \return false, with \a error set, when the field is missing, not an integer or the data is truncated. */
bool
extractLabels (const pcl::PCLPointCloud2 &cloud, std::vector<std::uint32_t> &labels, std::string &error,
               const std::string &field = "label");

/** \brief evaluateSegmentation() on the `label` fields of two clouds, which must have the same WIDTH x HEIGHT. */
bool
evaluateSegmentation (const pcl::PCLPointCloud2 &gt, const pcl::PCLPointCloud2 &machine,
                      const HooverOptions &options, HooverResult &result, std::string &error);

/** \brief evaluateSegmentation() on two clouds of points with a `label` member (e.g. pcl::PointXYZL), which must
  * have the same width x height. */
template <typename PointT>
bool
evaluateSegmentation (const pcl::PointCloud<PointT> &gt, const pcl::PointCloud<PointT> &machine,
                      const HooverOptions &options, HooverResult &result, std::string &error)
{
  if (gt.width != machine.width || gt.height != machine.height || gt.size () != machine.size ())
  {
    error = "the clouds differ in size: " + std::to_string (gt.width) + " x " + std::to_string (gt.height) +
            " vs " + std::to_string (machine.width) + " x " + std::to_string (machine.height);
    return false;
  }
  std::vector<std::uint32_t> a (gt.size ()), b (machine.size ());
  for (std::size_t i = 0; i < gt.size (); ++i)
  {
    a[i] = gt[i].label;
    b[i] = machine[i].label;
  }
  return evaluateSegmentation (a, b, options, result, error);
}

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * How well the parts of a segmentation recover the shapes of the ground-truth parts they detect.
 */
#pragma once

#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief A correctly detected ground-truth part and the superquadric the segmentation recovered for it. */
struct PartShapeComparison
{
  /** \brief The ground-truth part's label. */
  std::uint32_t gt_label {0};
  /** \brief The recovered part's label (in the segmentation's labelled cloud). */
  std::uint32_t machine_label {0};
  /** \brief Volume of the recovered superquadric over that of the ground-truth one. */
  double volume_ratio {0.0};
  /** \brief Semi-axes of each, sorted increasing, recovered over true (a limb's depth, width and length roughly). */
  Eigen::Vector3d size_ratio {Eigen::Vector3d::Zero ()};
};

/** \brief For every correct detection of a Hoover evaluation whose two regions are both superquadrics, compare
  * the recovered part with the ground-truth part. Regions without a part of that label, and planes, are skipped.
  * \param[in] result the evaluation (ground-truth labels must be the parts' labels: no label map or merge)
  * \param[in] gt_parts the ground-truth parts (e.g. a scan's X.gt.pcd)
  * \param[in] machine_parts the segmentation's parts (their labels are those of the labelled cloud)
  * \return one comparison per such detection, by increasing ground-truth label
  */
std::vector<PartShapeComparison>
comparePartShapes (const HooverResult &result, const std::vector<SuperquadricPart> &gt_parts,
                   const std::vector<SuperquadricPart> &machine_parts);

/** \brief The q-quantile (0 <= q <= 1) of the values by the nearest-rank rule on the sorted values; 0 when empty. */
double
quantile (std::vector<double> values, double q);

} // namespace superquadric
} // namespace pcl

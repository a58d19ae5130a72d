/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Where two labelled regions of a range image touch, and how the surface folds across that boundary. */
struct PartSeam
{
  /** \brief The smaller of the two regions' labels. */
  std::uint32_t label_a {0};
  /** \brief The larger of the two regions' labels (label_a < label_b). */
  std::uint32_t label_b {0};
  /** \brief Touching image-neighbour pairs (4-neighbours, one in each region, at most the gap apart in 3-D). */
  int contacts {0};
  /** \brief Contacts where the fold could be measured (a plane through at least 3 points on each side). */
  int measured {0};
  /** \brief Signed fold of the surface across the boundary, degrees, the median over the contacts. At each contact a
    * plane is fitted to each side's points within the band around its pixel (centroid c, unit normal n facing the
    * sensor), and the fold is 2 asin (s / 2) with s = (n_a - n_b) . (c_a - c_b) / |c_a - c_b| (the convexity criterion
    * of Stein et al., LCCP, CVPR 2014; two planes at a dihedral angle 180 - f give |f|). Positive: a convex ridge, as
    * over an edge of one solid; negative: a concave valley, where two solids meet (Hoffman and Richards' part
    * boundaries); about 0: smooth or flat. 0 when no contact could be measured. */
  double fold_deg {0.0};
};

/** \brief Median 3-D distance between finite 4-neighbours of the same non-zero label in an organized labelled
  * range image (the image's point spacing, for a gap such as findPartSeams()'s); 0 when there are none or the cloud
  * is not organized. */
double
medianNeighbourSpacing (const pcl::PointCloud<pcl::PointXYZL> &cloud);

/** \brief Finds the boundaries between touching labelled regions of an organized range image and measures how the
  * surface folds across each one (PartSeam::fold_deg), from local planes fitted on both sides of every contact.
  * Label 0 and non-finite points are ignored. Local, so a boundary that turns a corner (a small cube on a large
  * one, seen with two of its sides) is measured as well as a straight one.
  * \param[in] cloud organized labelled range image; its sensor_origin_ orients the normals
  * \param[in] max_gap two image neighbours touch when they are at most this far apart in 3-D (cloud units, > 0)
  * \param[in] band half width of the window of each local plane, pixels (>= 1)
  * \param[out] seams one per touching pair of labels, ordered by (label_a, label_b)
  * \param[out] error why nothing was measured (unorganized cloud, bad gap or band, non-finite sensor origin)
  * \return false with \a error set on such input (seams empty)
  */
bool
findPartSeams (const pcl::PointCloud<pcl::PointXYZL> &cloud, double max_gap, int band, std::vector<PartSeam> &seams,
               std::string &error);

} // namespace superquadric
} // namespace pcl

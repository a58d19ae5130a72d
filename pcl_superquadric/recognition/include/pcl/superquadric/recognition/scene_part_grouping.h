/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric_part.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Options of groupAdjacentParts() (docs/recognition.md#part-grouping). */
struct PartGroupingOptions
{
  /** \brief Two parts touch where image-neighbour points of the two lie at most this factor times the image's
    * median neighbour spacing apart in 3-D (a depth step larger than that is an occluding edge, not a seam).
    * Default 4.0; > 0. */
  double max_gap_factor {4.0};
  /** \brief Fewest touching image-neighbour pairs along the two parts' common boundary. Default 5; >= 1. */
  int min_contact {5};
  /** \brief One superquadric must explain the two parts' points together with an RMS distance of at most this
    * factor times the pooled RMS distance of each part to its own model (superquadric: radial distance; plane:
    * distance to the plane); the pooled RMS is taken at least min_rms. Default 2.5 (chosen on the benchmark sets:
    * docs/recognition.md#part-grouping); > 0 (pcl_sq_recognize -group_parts, where 0 turns grouping off). */
  double max_rms_ratio {2.5};
  /** \brief Floor of the pooled RMS distance (cloud units). Keeps two exact parts (RMS 0) groupable. Default 0
    * (none); >= 0. */
  double min_rms {0.0};
  /** \brief Two touching parts whose surface folds inward across their boundary by more than this many degrees
    * (PartSeam::fold_deg below minus this; findPartSeams()) are two solids meeting, as a limb meets the torso, and
    * never share a group. Default 10 (chosen on the benchmark sets: docs/recognition.md#part-grouping); >= 0,
    * 180 or more: no check (pcl_sq_recognize -group_fold). */
  double max_concave_fold_deg {10.0};
  /** \brief Two touching parts whose surface folds outward across their boundary by more than this many degrees (a
    * ridge: PartSeam::fold_deg above this) never share a group either. Grouping rejoins the pieces of a smooth part
    * that the segmentation cut in two, which meet smoothly; across a sharp ridge lie two faces of a polyhedral solid
    * (a box), which the segmentation describes as planes on purpose. Default 45 (chosen on the benchmark sets:
    * docs/recognition.md#part-grouping); >= 0, 180 or more: no check (pcl_sq_recognize -group_convex). */
  double max_convex_fold_deg {45.0};
  /** \brief Half width in pixels of the band on each side of a boundary whose points give the fold. Default 3;
    * >= 1. */
  int seam_band {3};
  /** \brief Fewest points in each part's region (smaller regions are not grouped). Default 30; >= 1. */
  int min_region_points {30};
  /** \brief Most parts in one group: pairs first, then groups grown by one touching part at a time while one
    * superquadric still explains them (a torso covered by several plane strips). Default 4; >= 2. */
  int max_members {4};
  /** \brief Most groups tried per group size (the first ones in their members' label order); bounds the time.
    * Default 400; >= 1. */
  int max_candidates {400};
};

/** \brief Touching scene parts that one superquadric explains nearly as well as their own models do. */
struct ScenePartGroup
{
  /** \brief The superquadric fitted to the members' points (label: left for the caller; support: the points). */
  SuperquadricPart part;
  /** \brief The members' labels, ascending. */
  std::vector<std::uint32_t> members;
  /** \brief RMS radial distance of the members' points to part.model (cloud units). */
  double rms {0.0};
  /** \brief The members' pooled RMS distance to their own models (cloud units). */
  double members_rms {0.0};
};

/** \brief Candidate groups of scene parts for part-level recognition over an imperfect segmentation: a part
  * covered by two segments (a torso in two pieces, or a superquadric and a plane strip) is also offered as the one
  * superquadric fitted to both. For every pair of scene parts (superquadrics or planes) that touch in the labelled
  * range image and do not meet in a concave fold or across a sharp ridge (findPartSeams(),
  * PartGroupingOptions::max_concave_fold_deg and max_convex_fold_deg),
  * the segmenter's final superquadric fit (SuperquadricFamily: fit, then refine seen from the cloud's
  * sensor_origin_) is made to the union of their points, and the pair is kept when that fit's RMS radial distance
  * is at most PartGroupingOptions::max_rms_ratio times the parts' pooled own RMS. A kept group is grown by each
  * part touching one of its members in turn, judged the same way, up to PartGroupingOptions::max_members parts.
  * Deterministic (candidates in their members' label order; the fits of one group size in parallel with OpenMP).
  * \param[in] cloud organized labelled range image (label = scene part label, 0 = none; NaN points skipped)
  * \param[in] parts the scene parts (unique labels)
  * \param[in] options grouping options
  * \param[out] groups the groups: the pairs, then the groups of three, ..., each size in its members' label order
  * \param[out] error why no grouping was possible (unorganized cloud, invalid options, non-finite sensor pose)
  * \return false with \a error set on such input (groups empty)
  */
bool
groupAdjacentParts (const pcl::PointCloud<pcl::PointXYZL> &cloud, const std::vector<SuperquadricPart> &parts,
                    const PartGroupingOptions &options, std::vector<ScenePartGroup> &groups, std::string &error);

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <cstddef>

namespace pcl
{
namespace superquadric
{
/** \brief What estimateDepthQuantisation found: whether the image's depth comes in discrete steps (as a Kinect's
  * 1/8-pixel disparity gives), and the step model step(d) = coefficient x d^2 at depth d. */
struct DepthQuantisation
{
  /** \brief True when the depth is quantised (see estimateDepthQuantisation for the test). */
  bool quantised {false};
  /** \brief Fraction of the neighbour pairs (without depth jump) whose depths are equal (to float precision). */
  double equal_fraction {0.0};
  /** \brief Step model: the depth step at depth d is coefficient x d^2 (1 / length unit); 0 when not quantised. */
  double coefficient {0.0};
  /** \brief Median depth of the valid points in front of the sensor (cloud units). */
  double median_depth {0.0};
  /** \brief The step at the median depth, coefficient x median_depth^2; 0 when not quantised. */
  double step {0.0};
  /** \brief Neighbour pairs examined. */
  std::size_t pairs {0};
};

/** \brief Detects depth quantisation in an organized range image and estimates its step model.
  *
  * The depth of a point is its distance along the sensor's viewing direction, (p - grid.sensor_origin) .
  * grid.sensor_axis. Every pair of 4-neighbouring valid points closer than \a max_step (no depth jump) is examined.
  * A sensor that measures disparity in discrete steps (a Kinect: 1/8 pixel) gives depths z = f b / disparity, so
  * two neighbours either have exactly the same depth or differ by whole steps, |z1 - z2| = k c z1 z2 with c = the
  * disparity step / (f b). The image is called quantised when
  *  - at least 30% of the pairs have equal depth (to 1e-6 of the coordinates' magnitude: float rounding of world
  *    coordinates is far smaller; continuous noise gives almost none, Kinect-class clouds about half:
  *    docs/segmentation.md#thresholds-and-quantised-depth), and
  *  - the non-zero steps keep away from zero: their 5th percentile of |z1 - z2| / (z1 z2) is at least 0.4 x c
  *    (continuous values, e.g. a noiseless fronto-parallel plane beside other surfaces, have no such gap).
  * c is the median of |z1 - z2| / (z1 z2) over the non-zero pairs up to 1.5 x their 20th percentile (the one-step
  * cluster; pairs on slanted surfaces differ by several steps). Deterministic (serial, no sampling).
  * \param[in] grid the range image, with its sensor pose
  * \param[in] max_step neighbours farther apart than this (3-D, cloud units, > 0) are a depth jump and not examined
  * \return the detection and, when quantised, the step model
  */
DepthQuantisation
estimateDepthQuantisation (const OrganizedPoints &grid, double max_step);

/** \brief Edge-preserving smoothing of quantised depth: every valid point moves along its ray from the sensor to a
  * bilateral average of the depths around it, with the range weight in units of the local depth step.
  *
  * A Kinect's depth comes in steps that grow with the square of the depth (about 3.5 cm at 3.5 m), so a smooth
  * surface comes out as terraces: its points lie up to half a step off the surface, more than any distance
  * threshold that keeps parts apart there. The average of the depths d_j of the valid pixels j within \a radius
  * pixels, weighted exp(-r^2 / (2 (radius/2)^2)) exp(-(d_j - d_i)^2 / (2 (range_sigma s_i)^2)) with s_i =
  * coefficient x d_i^2 the step at the point's own depth and pixels beyond 3 range_sigma steps left out, restores
  * the surface between the terraces and keeps depth jumps of a few steps. Deterministic.
  * \param[in,out] grid the range image; its points are replaced (valid flags unchanged)
  * \param[in] coefficient the step model (DepthQuantisation::coefficient); nothing is done when it is not positive
  * \param[in] radius window radius, pixels (>= 1)
  * \param[in] range_sigma range weight's sigma, in depth steps (> 0)
  * \return the number of points moved */
std::size_t
smoothQuantisedDepth (OrganizedPoints &grid, double coefficient, int radius = 3, double range_sigma = 1.0);

} // namespace superquadric
} // namespace pcl

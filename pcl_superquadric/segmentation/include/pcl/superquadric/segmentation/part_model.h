/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/point_types.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <Eigen/Core>

#include <memory>
#include <string>

namespace pcl
{
namespace superquadric
{
/** \brief A fitted part model of some family (a superquadric, a plane patch, ...): what the segmenter needs to
  * know about a description's model. Instances are immutable and may be shared between threads. */
class PartModel
{
public:
  virtual ~PartModel () = default;

  /** \brief The family's kind, as stored in the \c model_type field of superquadric PCD files. */
  virtual PartModelType
  type () const = 0;

  /** \brief Unsigned geometric distance of a point to the model's surface (cloud units); finite for finite
    * points. */
  virtual double
  distance (const Eigen::Vector3d &point) const = 0;

  /** \brief Unit normal of the model's surface near a point (its sign is not part of the contract); used to
    * check that a point's own surface orientation agrees with the model's. */
  virtual Eigen::Vector3d
  normal (const Eigen::Vector3d &point) const = 0;

  /** \brief Number of free parameters (the model's cost in minimum-description-length selection). */
  virtual std::size_t
  parameterCount () const = 0;

  /** \brief The model as a scene part (label, support and fit error are left for the caller to set). */
  virtual SuperquadricPart
  toPart () const = 0;

  /** \brief A copy. */
  virtual std::unique_ptr<PartModel>
  clone () const = 0;
};

/** \brief What is known of how a part's points were seen: the sensor's position in the points' frame. */
struct PartView
{
  /** \brief The sensor's position in the points' frame. */
  Eigen::Vector3d view_point {Eigen::Vector3d::Zero ()};
};

/** \brief A family of part models: fits models of its kind to points. The segmenter works through this
  * interface only, so a new family plugs in without touching it. Implementations must be thread-safe (fit() is
  * called from several threads at once) and deterministic. */
class PartModelFamily
{
public:
  virtual ~PartModelFamily () = default;

  /** \brief Short name, e.g. "superquadric" or "plane". */
  virtual std::string
  name () const = 0;

  /** \brief The kind of the models it produces. */
  virtual PartModelType
  type () const = 0;

  /** \brief The fewest points fit() accepts. */
  virtual std::size_t
  minimumPoints () const = 0;

  /** \brief The number of free parameters of its models (PartModel::parameterCount of every model it fits); lets
    * the segmenter bound a fit's description length before making it. */
  virtual std::size_t
  parameterCount () const = 0;

  /** \brief Fit a model to points.
    * \param[in] points 3xN finite points
    * \param[in] previous a model of this family to start from (warm start), or nullptr
    * \return the model, or nullptr when the points cannot be fitted (too few, degenerate)
    */
  virtual std::unique_ptr<PartModel>
  fit (const Eigen::Matrix3Xd &points, const PartModel *previous) const = 0;

  /** \brief The final fit of a part to the points it was given, after growing and selection (refineModel()). The
    * segmenter takes the result as it is: it must explain the points about as well as \a previous by the family's
    * own measure.
    * \param[in] points 3xN finite points
    * \param[in] previous the part's model so far (of this family)
    * \return the model, or nullptr when the points cannot be fitted
    */
  std::unique_ptr<PartModel>
  refine (const Eigen::Matrix3Xd &points, const PartModel &previous) const
  {
    return refineModel (points, previous, nullptr);
  }

  /** \brief refine() for points seen from \a view_point, the sensor's position in the points' frame: the points
    * are the side of a part that faces it (the superquadric family's depth prior uses it). The segmenter calls
    * this one, with the cloud's sensor origin.
    * \param[in] points 3xN finite points
    * \param[in] previous the part's model so far (of this family)
    * \param[in] view_point finite
    * \return the model, or nullptr when the points cannot be fitted
    */
  std::unique_ptr<PartModel>
  refine (const Eigen::Matrix3Xd &points, const PartModel &previous, const Eigen::Vector3d &view_point) const
  {
    PartView view;
    view.view_point = view_point;
    return refineModel (points, previous, &view);
  }

protected:
  /** \brief What refine() does: by default fit (points, &previous). A family whose warm starts can carry a shape
    * from a small seed that the whole region no longer supports lets a fresh fit compete (the superquadric family
    * does), and a family may use the view (the line of sight).
    * \param[in] points 3xN finite points
    * \param[in] previous the part's model so far (of this family)
    * \param[in] view how the points were seen, or nullptr when unknown
    */
  virtual std::unique_ptr<PartModel>
  refineModel (const Eigen::Matrix3Xd &points, const PartModel &previous, const PartView *view) const
  {
    (void) view;
    return fit (points, &previous);
  }
};

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/part_model.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

namespace pcl
{
namespace superquadric
{
/** \brief A superquadric as a part model: distance is the radial Euclidean distance. */
class SuperquadricPartModel : public PartModel
{
public:
  /** \brief Wraps a superquadric. */
  explicit SuperquadricPartModel (const Superquadric &model) : model_ (model) {}

  PartModelType type () const override { return PartModelType::SUPERQUADRIC; }
  double distance (const Eigen::Vector3d &point) const override { return model_.radialDistance (point); }
  Eigen::Vector3d normal (const Eigen::Vector3d &point) const override { return model_.normalAt (point); }
  std::size_t parameterCount () const override { return Superquadric::kParameterCount; }
  SuperquadricPart toPart () const override;
  std::unique_ptr<PartModel> clone () const override { return std::make_unique<SuperquadricPartModel> (*this); }

  /** \brief The superquadric. */
  const Superquadric &getSuperquadric () const { return model_; }

private:
  Superquadric model_;
};

/** \brief The superquadric family: SuperquadricFitter, warm-started from the previous model when given. */
class SuperquadricFamily : public PartModelFamily
{
public:
  /** \brief Family with defaultFitOptions(). */
  SuperquadricFamily () : options_ (defaultFitOptions ()) {}
  /** \brief Family with the given fit options. */
  explicit SuperquadricFamily (const FitOptions &options) : options_ (options) {}

  /** \brief Set the fit options. */
  void setFitOptions (const FitOptions &options) { options_ = options; }
  /** \brief Get the fit options. The growing fits (fit()) use them as they are; the final fit (refine()) adds the
    * one-sided restarts (finalFitOptions()) and the depth prior below, whatever the options' own. */
  const FitOptions &getFitOptions () const { return options_; }

  /** \brief The weight of the depth prior in a part's final fit (refine(); FitOptions::depth_prior_weight,
    * DepthPrior): a part is the side of a solid that faces the sensor, and its superquadric may not be deeper along
    * the line of sight than the points' own extents suggest without paying for it. 0 = off.
    * \param[in] weight in [0, kMaxDepthPriorWeight] (kDefaultDepthPriorWeight by default); another value is
    *            refused with PCL_ERROR and the weight kept */
  void setDepthPriorWeight (double weight);
  /** \brief Get the weight of the final fit's depth prior. */
  double getDepthPriorWeight () const { return depth_prior_weight_; }
  /** \brief The depth prior's cap across the line of sight, times the points' smaller half extent there
    * (FitOptions::depth_prior_ratio).
    * \param[in] ratio in (0, 100] (kDefaultDepthPriorRatio by default); another value is refused with PCL_ERROR */
  void setDepthPriorRatio (double ratio);
  /** \brief Get the depth prior's ratio. */
  double getDepthPriorRatio () const { return depth_prior_ratio_; }

  /** \brief The final fit's depth prior weight by default: a solid 1 mm deeper than the cap costs as much as every
    * point 1 mm off its surface. */
  static constexpr double kDefaultDepthPriorWeight = 1.0;
  /** \brief The depth prior's ratio by default (a round cross-section, with a margin). */
  static constexpr double kDefaultDepthPriorRatio = 1.25;
  /** \brief The largest depth prior weight FitOptions accepts. */
  static constexpr double kMaxDepthPriorWeight = kMaxFitDepthPriorWeight;

  /** \brief The family's default fit options: FitOptions with the APPROXIMATE_DISTANCE cost and the smallest of
    * equally good restarts (restart_volume_tolerance 0.03). The regions of a range image are surfaces seen from one
    * side; the Solina-Bajcsy cost (FitOptions' default) weights each point by the inverse of the semi-axis along its
    * normal, so it stretches such a surface's superquadric along the line of sight, and the radial distance
    * overstates the distance near the ends of elongated parts
    * (docs/segmentation.md#fitting-a-part-seen-from-one-side). */
  static FitOptions
  defaultFitOptions ()
  {
    FitOptions options;
    options.cost = FitCost::APPROXIMATE_DISTANCE;
    options.restart_volume_tolerance = 0.03;
    return options;
  }

  /** \brief The options of a part's final fit (refine()): \a options with the one-sided restarts on. */
  static FitOptions
  finalFitOptions (FitOptions options = defaultFitOptions ())
  {
    options.one_sided_restarts = true;
    return options;
  }

  std::string name () const override { return "superquadric"; }
  PartModelType type () const override { return PartModelType::SUPERQUADRIC; }
  std::size_t minimumPoints () const override { return SuperquadricFitter::kMinimumPoints; }
  std::size_t parameterCount () const override { return Superquadric::kParameterCount; }
  std::unique_ptr<PartModel> fit (const Eigen::Matrix3Xd &points, const PartModel *previous) const override;
protected:
  /** \brief SuperquadricFitter::fitWithRestarts() with finalFitOptions(), and with the depth prior
    * (setDepthPriorWeight()) when \a view is given: the previous model competes with fresh starts, among them the
    * solid behind a surface seen from one side, and of the equally good the smallest wins
    * (FitOptions::restart_volume_tolerance). Only the final fit uses the one-sided starts (in every seed's and
    * growing fit they were slower and worse: docs/segmentation.md#options-measured-and-left-at-their-defaults).
    * \param[in] points 3xN finite points
    * \param[in] previous the part's model so far
    * \param[in] view how the points were seen, or nullptr when unknown (no depth prior then)
    * \return the model, or nullptr when the points cannot be fitted */
  std::unique_ptr<PartModel> refineModel (const Eigen::Matrix3Xd &points, const PartModel &previous,
                                          const PartView *view) const override;

private:
  FitOptions options_;
  double depth_prior_weight_ {kDefaultDepthPriorWeight};
  double depth_prior_ratio_ {kDefaultDepthPriorRatio};
};

/** \brief A bounded plane patch: a point on the plane (the centroid), the unit normal, and the in-plane principal
  * axes with half extents. Distance is the distance to the infinite plane (the segmenter's regions keep patches
  * local). Stored in superquadric PCD files as model_type 1 (see PartModelType). */
class PlanePartModel : public PartModel
{
public:
  /** \brief Plane through \a centre; \a axes columns are the in-plane x, in-plane y and the normal. */
  PlanePartModel (const Eigen::Vector3d &centre, const Eigen::Matrix3d &axes, const Eigen::Vector2d &half_extents)
    : centre_ (centre), axes_ (axes), half_extents_ (half_extents)
  {}

  PartModelType type () const override { return PartModelType::PLANE; }
  double distance (const Eigen::Vector3d &point) const override
  {
    return std::abs (axes_.col (2).dot (point - centre_));
  }
  Eigen::Vector3d normal (const Eigen::Vector3d &) const override { return axes_.col (2); }
  std::size_t parameterCount () const override { return 3; }
  SuperquadricPart toPart () const override;
  std::unique_ptr<PartModel> clone () const override { return std::make_unique<PlanePartModel> (*this); }

  /** \brief The unit normal. */
  Eigen::Vector3d getNormal () const { return axes_.col (2); }
  /** \brief The centroid of the fitted points. */
  const Eigen::Vector3d &getCentre () const { return centre_; }
  /** \brief Half extents along the in-plane principal axes. */
  const Eigen::Vector2d &getHalfExtents () const { return half_extents_; }

private:
  Eigen::Vector3d centre_;
  Eigen::Matrix3d axes_;
  Eigen::Vector2d half_extents_;
};

/** \brief The plane family: total least squares (principal component analysis of the points). */
class PlaneFamily : public PartModelFamily
{
public:
  std::string name () const override { return "plane"; }
  PartModelType type () const override { return PartModelType::PLANE; }
  std::size_t minimumPoints () const override { return 3; }
  std::size_t parameterCount () const override { return 3; }
  std::unique_ptr<PartModel> fit (const Eigen::Matrix3Xd &points, const PartModel *previous) const override;
};

/** \brief The part model a scene part describes (a superquadric or a plane patch), e.g. one read from a superquadric
  * PCD file; nullptr when the part is invalid for its type. */
std::unique_ptr<PartModel>
makePartModel (const SuperquadricPart &part);

} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include <pcl/sample_consensus/sac_model.h>

namespace pcl
{
namespace superquadric
{
/** \brief Model type id reported by SampleConsensusModelSuperquadric::getModelType().
  *
  * PCL's SacModel enum has no superquadric entry and no range reserved for models outside PCL, and a value outside
  * the enum's range of values (0-31 while PCL has at most 32 models) is undefined behaviour. The id is therefore the
  * top of that range, as far from PCL's own ids (0-18 in PCL 1.13, appended in order) as it can be; a static_assert
  * below fails the build on a PCL whose ids reach it. To tell a superquadric model apart, do not compare ids:
  * getClassName () is "SampleConsensusModelSuperquadric" (isSuperquadricModel ()). */
constexpr pcl::SacModel SACMODEL_SUPERQUADRIC = static_cast<pcl::SacModel> (31);
static_assert (static_cast<int> (pcl::SACMODEL_ELLIPSE3D) < static_cast<int> (SACMODEL_SUPERQUADRIC),
               "PCL's SacModel ids reach SACMODEL_SUPERQUADRIC");

/** \brief True when \a model is a SampleConsensusModelSuperquadric (by PCL's class name, not the model id). */
template <typename PointT>
inline bool
isSuperquadricModel (const pcl::SampleConsensusModel<PointT> &model)
{
  return model.getClassName () == "SampleConsensusModelSuperquadric";
}

/** \brief A superquadric as a PCL sample-consensus model, usable unmodified with pcl::RandomSampleConsensus,
  * pcl::MEstimatorSampleConsensus, pcl::LeastMedianSquares and PCL's other estimators.
  *
  * Coefficients (11 floats): [a1, a2, a3, e1, e2, tx, ty, tz, phi, theta, psi] (ZYZ angles in radians).
  * Distances are radial Euclidean distances to the surface (Superquadric::radialDistance).
  * The minimal sample is 11 points (one per parameter); computeModelCoefficients fits them with
  * Levenberg-Marquardt from their centroid and scatter, optimizeModelCoefficients refits all
  * inliers with warm start. All const methods are thread-safe (no shared scratch), as PCL's OpenMP estimators
  * require.
  * \tparam PointT a point type with x, y, z
  */
template <typename PointT>
class SampleConsensusModelSuperquadric : public pcl::SampleConsensusModel<PointT>
{
public:
  using pcl::SampleConsensusModel<PointT>::model_name_;
  using pcl::SampleConsensusModel<PointT>::input_;
  using pcl::SampleConsensusModel<PointT>::indices_;
  using pcl::SampleConsensusModel<PointT>::error_sqr_dists_;
  using pcl::SampleConsensusModel<PointT>::isModelValid;
  using PointCloud = typename pcl::SampleConsensusModel<PointT>::PointCloud;
  using PointCloudPtr = typename pcl::SampleConsensusModel<PointT>::PointCloudPtr;
  using PointCloudConstPtr = typename pcl::SampleConsensusModel<PointT>::PointCloudConstPtr;
  using Ptr = std::shared_ptr<SampleConsensusModelSuperquadric<PointT>>;
  using ConstPtr = std::shared_ptr<const SampleConsensusModelSuperquadric<PointT>>;

  /** \brief Constructor for base SampleConsensusModelSuperquadric.
    * \param[in] cloud the input point cloud dataset
    * \param[in] random if true set the random seed to the current time, else use a fixed seed (12345)
    */
  SampleConsensusModelSuperquadric (const PointCloudConstPtr &cloud, bool random = false);

  /** \brief Constructor for base SampleConsensusModelSuperquadric.
    * \param[in] cloud the input point cloud dataset
    * \param[in] indices a vector of point indices to be used from \a cloud (pass finite points only)
    * \param[in] random if true set the random seed to the current time, else use a fixed seed (12345)
    */
  SampleConsensusModelSuperquadric (const PointCloudConstPtr &cloud, const pcl::Indices &indices,
                                    bool random = false);

  ~SampleConsensusModelSuperquadric () override = default;

  /** \brief The fitter options the model uses by default: FitOptions with 30 iterations. Every fit the model
    * makes is warm-started (a sample from its centroid and scatter, a refit from the coefficients), so
    * FitOptions::restarts never applies. */
  static FitOptions
  defaultFitOptions ()
  {
    FitOptions options;
    options.max_iterations = 30;
    return options;
  }

  /** \brief Set the options of the fitter used for samples and refits (cost, exponent bounds, ...). Start from
    * defaultFitOptions () to change one setting and keep the model's other defaults:
    * \code
    * FitOptions options = SampleConsensusModelSuperquadric<PointT>::defaultFitOptions ();
    * options.cost = FitCost::APPROXIMATE_DISTANCE;
    * model->setFitOptions (options);
    * \endcode */
  void setFitOptions (const FitOptions &options) { fit_options_ = options; }
  /** \brief Get the options of the fitter used for samples and refits. */
  const FitOptions &getFitOptions () const { return fit_options_; }

  /** \brief Fit a superquadric to the 11 (or more) sample points. \return false if the fit fails. */
  bool
  computeModelCoefficients (const pcl::Indices &samples, Eigen::VectorXf &model_coefficients) const override;

  /** \brief Refit to all inliers, starting from \a model_coefficients (may alias \a optimized_coefficients). */
  void
  optimizeModelCoefficients (const pcl::Indices &inliers, const Eigen::VectorXf &model_coefficients,
                             Eigen::VectorXf &optimized_coefficients) const override;

  /** \brief Radial distances of every input point to the model. */
  void
  getDistancesToModel (const Eigen::VectorXf &model_coefficients, std::vector<double> &distances) const override;

  /** \brief Indices of the points within \a threshold; fills error_sqr_dists_. */
  void
  selectWithinDistance (const Eigen::VectorXf &model_coefficients, const double threshold,
                        pcl::Indices &inliers) override;

  /** \brief Number of points within \a threshold. Thread-safe. */
  std::size_t
  countWithinDistance (const Eigen::VectorXf &model_coefficients, const double threshold) const override;

  /** \brief Project inliers radially onto the surface (towards or away from the centre). */
  void
  projectPoints (const pcl::Indices &inliers, const Eigen::VectorXf &model_coefficients,
                 PointCloud &projected_points, bool copy_data_fields = true) const override;

  /** \brief True when every given point is within \a threshold. */
  bool
  doSamplesVerifyModel (const std::set<pcl::index_t> &indices, const Eigen::VectorXf &model_coefficients,
                        const double threshold) const override;

  /** \brief Returns SACMODEL_SUPERQUADRIC. */
  pcl::SacModel
  getModelType () const override
  {
    return SACMODEL_SUPERQUADRIC;
  }

  /** \brief Coefficients to a Superquadric. */
  static Superquadric
  toSuperquadric (const Eigen::VectorXf &model_coefficients);

  /** \brief Superquadric to coefficients. */
  static Eigen::VectorXf
  toCoefficients (const Superquadric &model);

protected:
  /** \brief Checks the coefficient count, finiteness, positive sizes and exponents. */
  bool
  isModelValid (const Eigen::VectorXf &model_coefficients) const override;

  /** \brief Rejects samples with non-finite points or all points (nearly) coplanar. */
  bool
  isSampleGood (const pcl::Indices &samples) const override;

private:
  Eigen::Matrix3Xd
  gather (const pcl::Indices &indices) const;

  void
  initialise ();

  FitOptions fit_options_;
};

} // namespace superquadric
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/superquadric/fitting/impl/sample_consensus_model_superquadric.hpp>
#endif

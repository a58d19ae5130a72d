/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/fitting/sample_consensus_model_superquadric.h>

#include <pcl/common/point_tests.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace pcl
{
namespace superquadric
{
template <typename PointT>
SampleConsensusModelSuperquadric<PointT>::SampleConsensusModelSuperquadric (const PointCloudConstPtr &cloud,
                                                                            bool random)
  : pcl::SampleConsensusModel<PointT> (random)
{
  initialise ();
  this->setInputCloud (cloud);
}

template <typename PointT>
SampleConsensusModelSuperquadric<PointT>::SampleConsensusModelSuperquadric (const PointCloudConstPtr &cloud,
                                                                            const pcl::Indices &indices,
                                                                            bool random)
  : pcl::SampleConsensusModel<PointT> (cloud, indices, random)
{
  initialise ();
}

template <typename PointT>
void
SampleConsensusModelSuperquadric<PointT>::initialise ()
{
  model_name_ = "SampleConsensusModelSuperquadric";
  this->sample_size_ = Superquadric::kParameterCount;
  this->model_size_ = Superquadric::kParameterCount;
  fit_options_ = defaultFitOptions ();
}

template <typename PointT>
Eigen::Matrix3Xd
SampleConsensusModelSuperquadric<PointT>::gather (const pcl::Indices &indices) const
{
  Eigen::Matrix3Xd points (3, indices.size ());
  Eigen::Index n = 0;
  for (const pcl::index_t i : indices)
  {
    const PointT &p = (*input_)[i];
    if (pcl::isXYZFinite (p))
      points.col (n++) = Eigen::Vector3d (p.x, p.y, p.z);
  }
  points.conservativeResize (3, n);
  return points;
}

template <typename PointT>
Superquadric
SampleConsensusModelSuperquadric<PointT>::toSuperquadric (const Eigen::VectorXf &c)
{
  Superquadric::ParameterVector p = c.head<Superquadric::kParameterCount> ().template cast<double> ();
  return Superquadric::fromParameters (p);
}

template <typename PointT>
Eigen::VectorXf
SampleConsensusModelSuperquadric<PointT>::toCoefficients (const Superquadric &model)
{
  return model.toParameters ().cast<float> ();
}

template <typename PointT>
bool
SampleConsensusModelSuperquadric<PointT>::isSampleGood (const pcl::Indices &samples) const
{
  if (samples.size () < this->sample_size_)
    return false;
  const Eigen::Matrix3Xd points = gather (samples);
  if (points.cols () < static_cast<Eigen::Index> (samples.size ()))
    return false;
  const Eigen::Matrix3Xd centred = points.colwise () - points.rowwise ().mean ();
  const Eigen::Matrix3d scatter = centred * centred.transpose ();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> (scatter).eigenvalues ();
  // A (nearly) coplanar or collinear sample cannot define a solid.
  return ev[2] > 0.0 && ev[0] > 1e-6 * ev[2];
}

template <typename PointT>
bool
SampleConsensusModelSuperquadric<PointT>::computeModelCoefficients (const pcl::Indices &samples,
                                                                    Eigen::VectorXf &model_coefficients) const
{
  if (samples.size () < this->sample_size_)
  {
    PCL_ERROR ("[pcl::superquadric::%s::computeModelCoefficients] Need %u samples, got %zu.\n",
               model_name_.c_str (), this->sample_size_, samples.size ());
    return false;
  }
  const Eigen::Matrix3Xd points = gather (samples);
  if (points.cols () < static_cast<Eigen::Index> (this->sample_size_))
    return false;
  SuperquadricFitter fitter (fit_options_);
  const FitResult fit = fitter.fit (points, SuperquadricFitter::initialEstimate (points, 2));
  if (!fit.success)
    return false;
  model_coefficients = toCoefficients (fit.model);
  return isModelValid (model_coefficients);
}

template <typename PointT>
void
SampleConsensusModelSuperquadric<PointT>::optimizeModelCoefficients (const pcl::Indices &inliers,
                                                                     const Eigen::VectorXf &model_coefficients,
                                                                     Eigen::VectorXf &optimized_coefficients) const
{
  const Eigen::VectorXf initial = model_coefficients; // may alias optimized_coefficients
  optimized_coefficients = initial;
  if (!isModelValid (initial))
    return;
  const Eigen::Matrix3Xd points = gather (inliers);
  if (points.cols () < static_cast<Eigen::Index> (this->sample_size_))
  {
    PCL_DEBUG ("[pcl::superquadric::%s::optimizeModelCoefficients] Not enough inliers (%ld) to refine.\n",
               model_name_.c_str (), static_cast<long> (points.cols ()));
    return;
  }
  FitOptions options = fit_options_;
  options.max_iterations = 100;
  const FitResult fit = SuperquadricFitter (options).fit (points, toSuperquadric (initial));
  if (fit.success)
    optimized_coefficients = toCoefficients (fit.model);
}

template <typename PointT>
bool
SampleConsensusModelSuperquadric<PointT>::isModelValid (const Eigen::VectorXf &c) const
{
  if (!pcl::SampleConsensusModel<PointT>::isModelValid (c))
    return false;
  if (!c.allFinite ())
    return false;
  return c[0] > 0.0f && c[1] > 0.0f && c[2] > 0.0f && c[3] > 0.0f && c[4] > 0.0f;
}

template <typename PointT>
void
SampleConsensusModelSuperquadric<PointT>::getDistancesToModel (const Eigen::VectorXf &model_coefficients,
                                                               std::vector<double> &distances) const
{
  distances.clear ();
  if (!isModelValid (model_coefficients))
    return;
  const Superquadric sq = toSuperquadric (model_coefficients);
  distances.resize (indices_->size ());
  for (std::size_t i = 0; i < indices_->size (); ++i)
  {
    const PointT &p = (*input_)[(*indices_)[i]];
    distances[i] = pcl::isXYZFinite (p) ? sq.radialDistance (Eigen::Vector3d (p.x, p.y, p.z))
                                        : std::numeric_limits<double>::infinity ();
  }
}

template <typename PointT>
void
SampleConsensusModelSuperquadric<PointT>::selectWithinDistance (const Eigen::VectorXf &model_coefficients,
                                                                const double threshold, pcl::Indices &inliers)
{
  inliers.clear ();
  error_sqr_dists_.clear ();
  if (!isModelValid (model_coefficients))
    return;
  const Superquadric sq = toSuperquadric (model_coefficients);
  inliers.reserve (indices_->size ());
  error_sqr_dists_.reserve (indices_->size ());
  for (const pcl::index_t i : *indices_)
  {
    const PointT &p = (*input_)[i];
    if (!pcl::isXYZFinite (p))
      continue;
    const double d = sq.radialDistance (Eigen::Vector3d (p.x, p.y, p.z));
    if (d < threshold)
    {
      inliers.push_back (i);
      error_sqr_dists_.push_back (d * d);
    }
  }
}

template <typename PointT>
std::size_t
SampleConsensusModelSuperquadric<PointT>::countWithinDistance (const Eigen::VectorXf &model_coefficients,
                                                               const double threshold) const
{
  if (!isModelValid (model_coefficients))
    return 0;
  const Superquadric sq = toSuperquadric (model_coefficients);
  std::size_t count = 0;
  for (const pcl::index_t i : *indices_)
  {
    const PointT &p = (*input_)[i];
    if (pcl::isXYZFinite (p) && sq.radialDistance (Eigen::Vector3d (p.x, p.y, p.z)) < threshold)
      ++count;
  }
  return count;
}

template <typename PointT>
void
SampleConsensusModelSuperquadric<PointT>::projectPoints (const pcl::Indices &inliers,
                                                         const Eigen::VectorXf &model_coefficients,
                                                         PointCloud &projected_points, bool copy_data_fields) const
{
  if (!isModelValid (model_coefficients))
  {
    projected_points = *input_;
    return;
  }
  const Superquadric sq = toSuperquadric (model_coefficients);
  auto project = [&sq] (PointT &p) {
    if (!pcl::isXYZFinite (p))
      return;
    const Eigen::Vector3d world (p.x, p.y, p.z);
    const Eigen::Vector3d local = sq.toLocal (world);
    const double r = local.norm ();
    if (r == 0.0)
      return;
    // Along the ray from the centre the surface point is local * F^(-e1/2).
    const double factor = std::exp (-0.5 * sq.getEpsilon1 () * sq.logInsideOutside (world));
    const Eigen::Vector3d on = sq.toWorld (local * factor);
    p.x = static_cast<float> (on.x ());
    p.y = static_cast<float> (on.y ());
    p.z = static_cast<float> (on.z ());
  };
  if (copy_data_fields)
  {
    projected_points = *input_;
    for (const pcl::index_t i : inliers)
      project (projected_points[i]);
  }
  else
  {
    projected_points.clear ();
    projected_points.reserve (inliers.size ());
    for (const pcl::index_t i : inliers)
    {
      PointT p = (*input_)[i];
      project (p);
      projected_points.push_back (p);
    }
    projected_points.width = static_cast<std::uint32_t> (projected_points.size ());
    projected_points.height = 1;
  }
}

template <typename PointT>
bool
SampleConsensusModelSuperquadric<PointT>::doSamplesVerifyModel (const std::set<pcl::index_t> &indices,
                                                                const Eigen::VectorXf &model_coefficients,
                                                                const double threshold) const
{
  if (!isModelValid (model_coefficients))
    return false;
  const Superquadric sq = toSuperquadric (model_coefficients);
  for (const pcl::index_t i : indices)
  {
    const PointT &p = (*input_)[i];
    if (!pcl::isXYZFinite (p) || sq.radialDistance (Eigen::Vector3d (p.x, p.y, p.z)) > threshold)
      return false;
  }
  return true;
}

} // namespace superquadric
} // namespace pcl


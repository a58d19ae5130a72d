/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The descriptions of recover-and-select: a family fitted to points of the range image, the inliers of its model
 * and the description's value by minimum description length.
 */
#include "recover_and_select_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
/** Keeps the points of \a candidates within tau of the model; returns their squared distances. */
void
inliersOf (const OrganizedPoints &grid, const PartModel &model, const std::vector<int> &candidates, double tau,
           std::vector<int> &region, std::vector<float> &sqr_distance)
{
  region.clear ();
  sqr_distance.clear ();
  for (int idx : candidates)
  {
    const double d = model.distance (grid.points[idx]);
    if (d < tau)
    {
      region.push_back (idx);
      sqr_distance.push_back (static_cast<float> (d * d));
    }
  }
}
} // namespace

Eigen::Matrix3Xd
gather (const OrganizedPoints &grid, const std::vector<int> &indices, int limit)
{
  const std::size_t n = indices.size ();
  const std::size_t count = limit > 0 ? std::min<std::size_t> (n, static_cast<std::size_t> (limit)) : n;
  Eigen::Matrix3Xd m (3, count);
  const double stride = static_cast<double> (n) / static_cast<double> (count);
  for (std::size_t i = 0; i < count; ++i)
    m.col (i) = grid.points[indices[static_cast<std::size_t> (i * stride)]];
  return m;
}

/** MDL value of explaining the region's points with a model of \a parameters parameters. */
double
descriptionValue (const std::vector<float> &sqr_distance, std::size_t parameters, double tau,
                  const RecoverAndSelectParameters &p)
{
  double error = 0.0;
  for (float d2 : sqr_distance)
    error += d2;
  return p.point_weight * sqr_distance.size () - p.error_weight * error / (tau * tau) -
         p.parameter_weight * static_cast<double> (parameters);
}

/** The most a description of \a count points by a model of \a family can be worth: every point at no error. */
double
upperValue (std::size_t count, const PartModelFamily &family, const RecoverAndSelectParameters &p)
{
  return p.point_weight * static_cast<double> (count) -
         p.parameter_weight * static_cast<double> (family.parameterCount ());
}

double
rmsOf (const std::vector<float> &sqr_distance)
{
  if (sqr_distance.empty ())
    return 0.0;
  double s = 0.0;
  for (float d2 : sqr_distance)
    s += d2;
  return std::sqrt (s / sqr_distance.size ());
}

/** Fits family \a f to the candidate points; the description of its inliers. */
Description
refit (const OrganizedPoints &grid, const PartModelFamily &family, std::size_t f, const PartModel *warm,
       const std::vector<int> &candidates, double tau, const RecoverAndSelectParameters &p, double &value)
{
  Description trial;
  value = -std::numeric_limits<double>::infinity ();
  const Eigen::Matrix3Xd sample = gather (grid, candidates, p.fit_subsample);
  if (static_cast<std::size_t> (sample.cols ()) < family.minimumPoints ())
    return trial;
  std::shared_ptr<const PartModel> model = family.fit (sample, warm);
  if (!model)
    return trial;
  trial.model = model;
  trial.family = f;
  inliersOf (grid, *model, candidates, tau, trial.region, trial.sqr_distance);
  trial.rms = rmsOf (trial.sqr_distance);
  value = descriptionValue (trial.sqr_distance, model->parameterCount (), tau, p);
  return trial;
}

} // namespace detail
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The Levenberg-Marquardt loop of SuperquadricFitter: bounded steps on the superquadric's parameters.
 */
#include "fitting_detail.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
/** Rotation exp([w]x). */
Eigen::Matrix3d
expMap (const Eigen::Vector3d &w)
{
  const double angle = w.norm ();
  if (angle < 1e-300)
    return Eigen::Matrix3d::Identity ();
  return Eigen::AngleAxisd (angle, w / angle).toRotationMatrix ();
}

Superquadric
applyStep (const Superquadric &model, const Vec11 &step, const Bounds &bounds, bool shape_active)
{
  Superquadric next = model;
  next.setTranslation (model.getTranslation () + step.segment<3> (kPoseFirst));
  next.setRotation (model.getRotation () * expMap (step.tail<3> ()));
  if (!shape_active)
    return next;
  Eigen::Vector3d size = model.getSize () + step.head<3> ();
  for (int k = 0; k < 3; ++k)
    size[k] = std::clamp (size[k], bounds.min_size, bounds.max_size);
  next.setSize (size);
  next.setShape (std::clamp (model.getEpsilon1 () + step[3], bounds.min_epsilon, bounds.max_epsilon),
                 std::clamp (model.getEpsilon2 () + step[4], bounds.min_epsilon, bounds.max_epsilon));
  return next;
}
} // namespace

LmOutcome
levenbergMarquardt (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, Superquadric model,
                    FitCost cost, FitMode mode, const Bounds &bounds, int max_iterations, double tolerance,
                    const ViewPriors *prior)
{
  const int first = mode == FitMode::POSE_ONLY ? kPoseFirst : 0;
  const int n = Superquadric::kParameterCount - first;
  LmOutcome out;
  Evaluation current = evaluate (points, weights, model, cost, true, prior);
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it)
  {
    out.iterations = it + 1;
    const Eigen::MatrixXd jtj = current.jtj.bottomRightCorner (n, n);
    const Eigen::VectorXd jtr = current.jtr.tail (n);
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt)
    {
      Eigen::MatrixXd damped = jtj;
      for (int k = 0; k < n; ++k)
        damped (k, k) += lambda * std::max (jtj (k, k), 1e-12);
      const Eigen::LDLT<Eigen::MatrixXd> solver (damped);
      Eigen::VectorXd delta = solver.solve (-jtr);
      if (!delta.allFinite ())
      {
        lambda *= 10.0;
        continue;
      }
      // Decrease predicted by the linearised model: cost(delta) ~ cost + 2 g'delta + delta' H delta.
      const double predicted = -2.0 * jtr.dot (delta) - delta.dot (jtj * delta);
      if (predicted <= tolerance * std::max (current.cost, 1e-30))
      {
        out.converged = true;
        out.model = model;
        out.cost = current.cost;
        return out;
      }
      Vec11 step = Vec11::Zero ();
      step.tail (n) = delta;
      const Superquadric candidate = applyStep (model, step, bounds, first == 0);
      Evaluation trial = evaluate (points, weights, candidate, cost, true, prior);
      if (std::isfinite (trial.cost) && trial.cost <= current.cost)
      {
        const double decrease = current.cost - trial.cost;
        model = candidate;
        current = trial;
        lambda = std::max (lambda * 0.3, 1e-9);
        accepted = true;
        if (decrease <= tolerance * std::max (current.cost, 1e-30))
        {
          out.converged = true;
          out.model = model;
          out.cost = current.cost;
          return out;
        }
      }
      else
        lambda *= 10.0;
    }
    if (!accepted)
    {
      // No step decreases the cost: a (local) minimum within the numerical precision.
      out.converged = true;
      break;
    }
  }
  out.model = model;
  out.cost = current.cost;
  return out;
}

} // namespace detail
} // namespace superquadric
} // namespace pcl

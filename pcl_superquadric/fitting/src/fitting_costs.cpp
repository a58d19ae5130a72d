/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Costs and gradients of SuperquadricFitter: the per-point residuals and their derivatives, the normal
 * equations, distances of points to a model.
 */
#include "fitting_detail.h"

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
/** \brief Residual of one point under \a cost and, when \a gradient is given, its derivatives with respect to
  * [a1 a2 a3 e1 e2 tx ty tz wx wy wz] (rotation vector w in the local frame, at w = 0). */
double
residualAndGradient (const Eigen::Vector3d &point, const ModelConstants &c, FitCost cost, Vec11 *gradient)
{
  const double e1 = c.e1;
  const Eigen::Vector3d p = c.toLocal (point);

  // Clamp coordinates away from zero, keeping their sign, so that logs and 1/x stay finite.
  Eigen::Vector3d pc;
  for (int k = 0; k < 3; ++k)
    pc[k] = std::abs (p[k]) < kTinyMagnitude ? (p[k] < 0.0 ? -kTinyMagnitude : kTinyMagnitude) : p[k];

  const double lx = std::log (std::abs (pc.x ())) - c.log_size[0];
  const double ly = std::log (std::abs (pc.y ())) - c.log_size[1];
  const double lz = std::log (std::abs (pc.z ())) - c.log_size[2];
  const double log_a = c.two_over_e2 * lx;
  const double log_b = c.two_over_e2 * ly;
  // log-sum-exp, keeping the softmax weights for the derivatives
  const double ratio_ab = std::exp (-std::abs (log_a - log_b));
  const double log_s = std::max (log_a, log_b) + std::log1p (ratio_ab);
  const double log_t = c.e2_over_e1 * log_s;
  const double log_c = c.two_over_e1 * lz;
  const double ratio_tc = std::exp (-std::abs (log_t - log_c));
  const double log_f = std::max (log_t, log_c) + std::log1p (ratio_tc);

  double residual = 0.0;
  double d_res_d_logf = 0.0; // d residual / d log F
  double direct_e1 = 0.0; // explicit dependence of the residual on e1, besides through log F
  double direct_size = 0.0; // explicit dependence on a_k is direct_size / (2 a_k)
  double direct_p = 0.0; // explicit dependence on the local point is direct_p * p

  if (cost == FitCost::SOLINA_BAJCSY)
  {
    const double vol = c.volume_factor;
    const double vol_g = vol * std::exp (e1 * log_f); // sqrt (a1 a2 a3) F^e1
    residual = vol_g - vol;
    if (!gradient)
      return residual;
    d_res_d_logf = vol_g * e1;
    direct_e1 = vol_g * log_f; // d/d e1 of F^e1 at fixed F
    direct_size = residual;
  }
  else
  {
    const double r = p.norm ();
    if (r < kTinyMagnitude)
    {
      // At the centre the radial direction is undefined: distance to the nearest surface point along an axis.
      residual = -c.min_size;
      if (gradient)
        gradient->setZero ();
      return residual;
    }
    const double h = surfaceRadius (r, log_f, c.half_e1); // r F^(-e1/2)
    residual = r - h;
    if (!gradient && cost == FitCost::RADIAL_DISTANCE)
      return residual;
    d_res_d_logf = c.half_e1 * h;
    direct_e1 = 0.5 * h * log_f;
    // d(r - h)/dp at fixed F: p/r - h p/r^2
    direct_p = (1.0 - h / r) / r;
  }

  // Derivatives of log F through the two softmax (log-sum-exp) weights.
  const double w_hi_ab = 1.0 / (1.0 + ratio_ab);
  const double w_a = log_a >= log_b ? w_hi_ab : 1.0 - w_hi_ab;
  const double w_b = 1.0 - w_a;
  const double w_hi_tc = 1.0 / (1.0 + ratio_tc);
  const double w_t = log_t >= log_c ? w_hi_tc : 1.0 - w_hi_tc;
  const double w_c = 1.0 - w_t;
  const double k_t = w_t * c.e2_over_e1; // d log F / d log S
  const double inv_e1 = 1.0 / e1;
  // e1: log T = (e2/e1) log S, log C = 2 lz / e1
  const double dlogf_de1 = -(w_t * log_t + w_c * log_c) * inv_e1;
  // e2: d log S / d e2 = -(w_a log A + w_b log B) / e2 ; d log T / d e2 = (e2/e1) dlogS + log S / e1
  const double dlogf_de2 = w_t * (log_s - (w_a * log_a + w_b * log_b)) * inv_e1;

  double cosine = 1.0;
  if (cost == FitCost::APPROXIMATE_DISTANCE)
  {
    // (wx / x, wy / y, wz / z), with wx, wy, wz the shares of the coordinates in log F, is e1 / 2 times the
    // gradient of log F: along the normal.
    const Eigen::Vector3d m (w_t * w_a / pc.x (), w_t * w_b / pc.y (), w_c / pc.z ());
    const double m_norm = m.norm ();
    if (m_norm > 0.0 && std::isfinite (m_norm))
      residual = approximateDistanceLocal (p, residual, m / m_norm, c.size, e1, c.e2, cosine);
    if (!gradient)
      return residual;
  }

  const double kx = d_res_d_logf * k_t * w_a; // d residual / d log A
  const double ky = d_res_d_logf * k_t * w_b;
  const double kz = d_res_d_logf * w_c;
  Vec11 &g = *gradient;
  g[0] = direct_size * c.inv_two_size[0] + kx * c.dlogf_dsize[0];
  g[1] = direct_size * c.inv_two_size[1] + ky * c.dlogf_dsize[1];
  g[2] = direct_size * c.inv_two_size[2] + kz * c.dlogf_dsize[2];
  g[3] = direct_e1 + d_res_d_logf * dlogf_de1;
  g[4] = d_res_d_logf * dlogf_de2;
  // d residual / d local point
  const Eigen::Vector3d g_p (direct_p * p.x () + kx * c.two_over_e2 / pc.x (),
                             direct_p * p.y () + ky * c.two_over_e2 / pc.y (),
                             direct_p * p.z () + kz * c.two_over_e1 / pc.z ());
  // p = R^T (x - t): d/dt = -R g_p ; rotation R = R0 exp([w]x): dp/dw = [p]x, so d/dw = g_p x p.
  g.segment<3> (kPoseFirst) = -(c.rotation * g_p);
  g.segment<3> (kPoseFirst + 3) = g_p.cross (p);
  // APPROXIMATE_DISTANCE: Gauss-Newton with the radial gradient times the cosine, the gradient of the
  // tangent-plane distance without the cosine's own derivative (which multiplies a residual that vanishes at
  // the fit); the residual it goes with agrees with that distance to first order on smooth stretches.
  if (cost == FitCost::APPROXIMATE_DISTANCE)
    g *= cosine;
  return residual;
}

/** \brief Accumulates the weighted normal equations J^T W J and J^T W r block by block. The gradients of a
  * block of points are stored parameter by parameter (contiguous over the points), so that each of the 66
  * distinct entries of J^T W J is one vectorised dot product per block instead of a scalar update per point. */
class NormalEquations
{
public:
  /** Adds one point: gradient \a g, residual \a r, weight \a w. */
  void
  add (const Vec11 &g, double r, double w)
  {
    gradients_.row (fill_) = g.transpose ();
    weighted_.row (fill_) = w * g.transpose ();
    residuals_[fill_] = r;
    if (++fill_ == kBlock)
      flush ();
  }

  /** Adds the pending points and returns the full symmetric J^T W J and J^T W r. */
  void
  finish (Mat11 &jtj, Vec11 &jtr)
  {
    if (fill_ > 0)
    {
      gradients_.bottomRows (kBlock - fill_).setZero ();
      weighted_.bottomRows (kBlock - fill_).setZero ();
      residuals_.tail (kBlock - fill_).setZero ();
      flush ();
    }
    jtj_.triangularView<Eigen::StrictlyUpper> () = jtj_.transpose ();
    jtj = jtj_;
    jtr = jtr_;
  }

private:
  static constexpr int kBlock = 32;

  void
  flush ()
  {
    for (int col = 0; col < 11; ++col)
    {
      for (int row = col; row < 11; ++row)
        jtj_ (row, col) += gradients_.col (row).dot (weighted_.col (col));
      jtr_[col] += weighted_.col (col).dot (residuals_);
    }
    fill_ = 0;
  }

  Eigen::Matrix<double, kBlock, 11> gradients_;
  Eigen::Matrix<double, kBlock, 11> weighted_; // gradients times the point weights
  Eigen::Matrix<double, kBlock, 1> residuals_;
  Mat11 jtj_ {Mat11::Zero ()}; // lower triangle until finish ()
  Vec11 jtr_ {Vec11::Zero ()};
  int fill_ {0};
};
} // namespace

Evaluation
evaluate (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model,
          FitCost cost, bool with_jacobian, const ViewPriors *prior)
{
  Evaluation ev;
  Vec11 g;
  const ModelConstants constants (model);
  NormalEquations normal;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
  {
    const double w = weights ? (*weights)[i] : 1.0;
    if (w <= kNegligibleWeight)
      continue;
    const double r = residualAndGradient (points.col (i), constants, cost, with_jacobian ? &g : nullptr);
    ev.cost += w * r * r;
    if (with_jacobian)
      normal.add (g, r, w);
  }
  // The priors are never combined with weights (robust mode has none: viewPriorsFor), so they count every point.
  if (prior && prior->depth.active ())
  {
    const double r = prior->depth.residual (model, static_cast<double> (points.cols ()), with_jacobian ? &g : nullptr);
    ev.cost += r * r;
    if (with_jacobian)
      normal.add (g, r, 1.0);
  }
  if (with_jacobian)
    normal.finish (ev.jtj, ev.jtr);
  return ev;
}

/** \brief Weighted root-mean-square of precomputed distances (unit weights when \a weights is null). */
double
weightedRms (const std::vector<double> &distance, const std::vector<double> *weights)
{
  double sum = 0.0;
  double wsum = 0.0;
  for (std::size_t i = 0; i < distance.size (); ++i)
  {
    const double w = weights ? (*weights)[i] : 1.0;
    sum += w * distance[i] * distance[i];
    wsum += w;
  }
  return wsum > 0.0 ? std::sqrt (sum / wsum) : 0.0;
}

/** \brief Radial distances of all points to a model. */
std::vector<double>
radialDistances (const Eigen::Matrix3Xd &points, const Superquadric &model)
{
  const ModelConstants constants (model);
  std::vector<double> distance (points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    distance[i] = radialDistance (constants, points.col (i));
  return distance;
}

double
weightedRmsDistance (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model)
{
  return weightedRms (radialDistances (points, model), weights);
}

} // namespace detail

using detail::ModelConstants;
using detail::residualAndGradient;
using detail::Vec11;

double
pointResidual (const Eigen::Vector3d &point, const Superquadric &model, FitCost cost, Vec11 &gradient)
{
  return residualAndGradient (point, ModelConstants (model), cost, &gradient);
}

} // namespace superquadric
} // namespace pcl

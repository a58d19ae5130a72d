/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/superquadric.h>
#include <pcl/superquadric/common/math_utils.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pcl
{
namespace superquadric
{
double
signedPow (double x, double p)
{
  if (x == 0.0)
    return 0.0;
  const double v = std::pow (std::abs (x), p);
  return x < 0.0 ? -v : v;
}

double
logInsideOutsideLocal (const Eigen::Vector3d &local, const Eigen::Vector3d &size, double e1, double e2)
{
  const double lx = safeLogAbs (local.x ()) - std::log (size[0]);
  const double ly = safeLogAbs (local.y ()) - std::log (size[1]);
  const double lz = safeLogAbs (local.z ()) - std::log (size[2]);
  const double log_s = logSumExp (2.0 * lx / e2, 2.0 * ly / e2);
  return logSumExp ((e2 / e1) * log_s, 2.0 * lz / e1);
}

double
approximateDistanceLocal (const Eigen::Vector3d &local, double radial, const Eigen::Vector3d &normal,
                          const Eigen::Vector3d &size, double e1, double e2, double &cosine)
{
  // Below this cosine the tangent plane is too oblique to the ray: beyond a sharp edge the point may lie close to
  // the plane and far from the surface. Above it the tangent-plane distance is at least this fraction of the
  // radial distance, which bounds the Euclidean distance from above.
  constexpr double kObliqueCosine = 0.8;
  const double r = local.norm ();
  // G = F^(e1/2) is homogeneous of degree one, so grad G . p = G > 0 (Euler): the cosine is positive.
  cosine = r > 0.0 ? std::clamp (local.dot (normal) / r, 0.0, 1.0) : 1.0;
  if (!std::isfinite (cosine))
    cosine = 1.0;
  if (cosine > kObliqueCosine)
    return radial * cosine;
  const Eigen::Vector3d foot = local - (radial * cosine) * normal;
  if (!(foot.squaredNorm () > 0.0))
    return radial;
  const Eigen::Vector3d surface = foot * std::exp (-0.5 * e1 * logInsideOutsideLocal (foot, size, e1, e2));
  const double distance = (local - surface).norm ();
  return std::isfinite (distance) && distance < std::abs (radial) ? std::copysign (distance, radial) : radial;
}

Superquadric::Superquadric (const Eigen::Vector3d &size, double e1, double e2,
                            const Eigen::Vector3d &translation, const Eigen::Matrix3d &rotation)
  : size_ (size), e1_ (e1), e2_ (e2), translation_ (translation), rotation_ (rotation)
{}

Superquadric
Superquadric::fromParameters (const ParameterVector &p)
{
  return Superquadric (p.segment<3> (0), p[3], p[4], p.segment<3> (5),
                       rotationFromEulerZYZ (p[8], p[9], p[10]));
}

Superquadric::ParameterVector
Superquadric::toParameters () const
{
  ParameterVector p;
  p << size_, e1_, e2_, translation_, getEulerZYZ ();
  return p;
}

Eigen::Isometry3d
Superquadric::getPose () const
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.linear () = rotation_;
  pose.translation () = translation_;
  return pose;
}

void
Superquadric::setPose (const Eigen::Isometry3d &pose)
{
  rotation_ = pose.linear ();
  translation_ = pose.translation ();
}

double
Superquadric::logInsideOutside (const Eigen::Vector3d &world) const
{
  return logInsideOutsideLocal (toLocal (world), size_, e1_, e2_);
}

double
Superquadric::insideOutside (const Eigen::Vector3d &world) const
{
  return std::exp (logInsideOutside (world));
}

double
Superquadric::insideOutsidePowE1 (const Eigen::Vector3d &world) const
{
  return std::exp (e1_ * logInsideOutside (world));
}

double
Superquadric::signedRadialDistance (const Eigen::Vector3d &world) const
{
  const Eigen::Vector3d local = toLocal (world);
  const double r = local.norm ();
  if (r == 0.0)
    return -size_.minCoeff ();
  const double log_f = logInsideOutsideLocal (local, size_, e1_, e2_);
  // r (1 - F^(-e1/2)) = r - exp(log r - e1/2 log F): no overflow near the centre.
  return r - std::exp (std::log (r) - 0.5 * e1_ * log_f);
}

double
Superquadric::radialDistance (const Eigen::Vector3d &world) const
{
  return std::abs (signedRadialDistance (world));
}

double
Superquadric::signedApproximateDistance (const Eigen::Vector3d &world) const
{
  const Eigen::Vector3d local = toLocal (world);
  if (local.squaredNorm () == 0.0)
    return -size_.minCoeff ();
  double cosine = 1.0;
  return approximateDistanceLocal (local, signedRadialDistance (world), rotation_.transpose () * normalAt (world),
                                   size_, e1_, e2_, cosine);
}

double
Superquadric::approximateDistance (const Eigen::Vector3d &world) const
{
  return std::abs (signedApproximateDistance (world));
}

Eigen::Vector3d
Superquadric::normalAt (const Eigen::Vector3d &world) const
{
  const Eigen::Vector3d local = toLocal (world);
  if (local.x () == 0.0 && local.y () == 0.0)
    return rotation_.col (2) * (local.z () < 0.0 ? -1.0 : 1.0);
  // dF/dx is proportional to S^(e2/e1 - 1) |x/a1|^(2/e2 - 1) sign(x) / a1 with S = |x/a1|^(2/e2) + |y/a2|^(2/e2),
  // and dF/dz to |z/a3|^(2/e1 - 1) sign(z) / a3: logarithms first, then scaled by the largest.
  const double lx = safeLogAbs (local.x ()) - std::log (size_[0]);
  const double ly = safeLogAbs (local.y ()) - std::log (size_[1]);
  const double lz = safeLogAbs (local.z ()) - std::log (size_[2]);
  const double log_s = logSumExp (2.0 * lx / e2_, 2.0 * ly / e2_);
  const double gx = (e2_ / e1_ - 1.0) * log_s + (2.0 / e2_ - 1.0) * lx - std::log (size_[0]);
  const double gy = (e2_ / e1_ - 1.0) * log_s + (2.0 / e2_ - 1.0) * ly - std::log (size_[1]);
  const double gz = (2.0 / e1_ - 1.0) * lz - std::log (size_[2]);
  const double top = std::max ({gx, gy, gz});
  Eigen::Vector3d n (std::copysign (std::exp (gx - top), local.x ()), std::copysign (std::exp (gy - top), local.y ()),
                     std::copysign (std::exp (gz - top), local.z ()));
  const double norm = n.norm ();
  if (!(norm > 0.0) || !std::isfinite (norm))
    return (rotation_ * local).normalized ();
  return rotation_ * (n / norm);
}

Eigen::Vector3d
Superquadric::surfacePoint (double eta, double omega) const
{
  const double ce = signedPow (std::cos (eta), e1_);
  const Eigen::Vector3d local (size_[0] * ce * signedPow (std::cos (omega), e2_),
                               size_[1] * ce * signedPow (std::sin (omega), e2_),
                               size_[2] * signedPow (std::sin (eta), e1_));
  return toWorld (local);
}

Eigen::Vector3d
Superquadric::surfaceNormal (double eta, double omega) const
{
  const double ce = signedPow (std::cos (eta), 2.0 - e1_);
  Eigen::Vector3d n (ce * signedPow (std::cos (omega), 2.0 - e2_) / size_[0],
                     ce * signedPow (std::sin (omega), 2.0 - e2_) / size_[1],
                     signedPow (std::sin (eta), 2.0 - e1_) / size_[2]);
  const double norm = n.norm ();
  if (!(norm > 0.0) || !std::isfinite (norm))
    n = Eigen::Vector3d::UnitZ () * (eta >= 0.0 ? 1.0 : -1.0);
  else
    n /= norm;
  return rotation_ * n;
}

double
Superquadric::volume () const
{
  // V = 2/3 a1 a2 a3 e1 e2 B(e1/2, e1) B(e2/2, e2/2)
  return 2.0 / 3.0 * size_.prod () * e1_ * e2_ * betaFunction (0.5 * e1_, e1_) *
         betaFunction (0.5 * e2_, 0.5 * e2_);
}

Eigen::Vector3d
Superquadric::principalMoments () const
{
  // Second moments of the solid (unit density), from the spherical-product parameterisation:
  //   int x^2 dV = 2/5 a1^3 a2 a3 e1 e2 B(2 e1, e1/2) B(3 e2/2, e2/2)   (y: a2^2 instead of a1^2)
  //   int z^2 dV = 2/5 a1 a2 a3^3 e1 e2 B(e1, 3 e1/2) B(e2/2, e2/2)
  const double common = 0.4 * size_.prod () * e1_ * e2_;
  const double xy_factor = common * betaFunction (2.0 * e1_, 0.5 * e1_) * betaFunction (1.5 * e2_, 0.5 * e2_);
  const double sxx = xy_factor * size_[0] * size_[0];
  const double syy = xy_factor * size_[1] * size_[1];
  const double szz =
      common * size_[2] * size_[2] * betaFunction (e1_, 1.5 * e1_) * betaFunction (0.5 * e2_, 0.5 * e2_);
  return {syy + szz, sxx + szz, sxx + syy};
}

int
Superquadric::minimalInertiaAxisIndex () const
{
  const Eigen::Vector3d m = principalMoments ();
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (m[k] < m[best] * (1.0 - 1e-12))
      best = k;
  return best;
}

Eigen::Vector3d
Superquadric::minimalInertiaAxis () const
{
  return rotation_.col (minimalInertiaAxisIndex ());
}

std::array<Eigen::Vector3d, 2>
Superquadric::poles () const
{
  const int k = minimalInertiaAxisIndex ();
  const Eigen::Vector3d offset = rotation_.col (k) * size_[k];
  return {translation_ + offset, translation_ - offset};
}

bool
Superquadric::isValid () const
{
  return size_.allFinite () && translation_.allFinite () && rotation_.allFinite () && std::isfinite (e1_) &&
         std::isfinite (e2_) && (size_.array () > 0.0).all () && e1_ > 0.0 && e2_ > 0.0;
}

std::string
Superquadric::toString () const
{
  std::ostringstream out;
  const Eigen::Vector3d angles = getEulerZYZ ();
  out << "a=(" << size_[0] << ", " << size_[1] << ", " << size_[2] << ") e=(" << e1_ << ", " << e2_
      << ") t=(" << translation_[0] << ", " << translation_[1] << ", " << translation_[2] << ") zyz=("
      << angles[0] << ", " << angles[1] << ", " << angles[2] << ")";
  return out.str ();
}

} // namespace superquadric
} // namespace pcl

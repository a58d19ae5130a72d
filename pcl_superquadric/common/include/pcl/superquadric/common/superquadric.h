/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/euler_zyz.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>

namespace pcl
{
namespace superquadric
{
/** \brief A superquadric (superellipsoid) in general position: size a1, a2, a3, shape e1 (north-south,
  * along local z) and e2 (east-west, in the local x-y plane), a translation and a rotation.
  *
  * The surface in the local frame is Eq. (1) of Krivic & Solina (2004); the inside-outside function is the
  * standard one (Barr 1981; Jaklic, Leonardis & Solina 2000)
  * \f[ F(x,y,z) = \left( \left|\frac{x}{a_1}\right|^{2/\epsilon_2} + \left|\frac{y}{a_2}\right|^{2/\epsilon_2}
  *     \right)^{\epsilon_2/\epsilon_1} + \left|\frac{z}{a_3}\right|^{2/\epsilon_1}, \f]
  * with F < 1 inside, F = 1 on and F > 1 outside the surface. (The printed Eq. (2) of the paper has
  * exponent e1/2 on the x-y term; that is a typesetting error, it is inconsistent with Eq. (1).)
  *
  * The pose maps local to world coordinates: p_world = rotation * p_local + translation; the rotation is
  * parameterised with the paper's ZYZ Euler angles (phi, theta, psi), see rotationFromEulerZYZ().
  *
  * The 11-parameter vector layout used throughout the library (fitting, sample consensus coefficients) is
  * [a1, a2, a3, e1, e2, tx, ty, tz, phi, theta, psi].
  */
class Superquadric
{
public:
  /** \brief Number of parameters of a superquadric in the parameter-vector layout. */
  static constexpr int kParameterCount = 11;
  using ParameterVector = Eigen::Matrix<double, kParameterCount, 1>;

  /** \brief A unit sphere at the origin. */
  Superquadric () = default;

  /** \brief Superquadric from size, shape and pose.
    * \param[in] size the semi-axes a1, a2, a3 (positive)
    * \param[in] e1 north-south shape exponent
    * \param[in] e2 east-west shape exponent
    * \param[in] translation the centre in world coordinates
    * \param[in] rotation local-to-world rotation
    */
  Superquadric (const Eigen::Vector3d &size, double e1, double e2,
                const Eigen::Vector3d &translation = Eigen::Vector3d::Zero (),
                const Eigen::Matrix3d &rotation = Eigen::Matrix3d::Identity ());

  /** \brief Superquadric from an 11-vector [a1 a2 a3 e1 e2 tx ty tz phi theta psi]. */
  static Superquadric
  fromParameters (const ParameterVector &parameters);

  /** \brief The 11-vector [a1 a2 a3 e1 e2 tx ty tz phi theta psi]. */
  ParameterVector
  toParameters () const;

  /** \brief Set the semi-axes a1, a2, a3. */
  void setSize (const Eigen::Vector3d &size) { size_ = size; }
  /** \brief Get the semi-axes a1, a2, a3. */
  const Eigen::Vector3d &getSize () const { return size_; }

  /** \brief Set the shape exponents. \param[in] e1 north-south \param[in] e2 east-west */
  void setShape (double e1, double e2) { e1_ = e1; e2_ = e2; }
  /** \brief Get the north-south shape exponent e1. */
  double getEpsilon1 () const { return e1_; }
  /** \brief Get the east-west shape exponent e2. */
  double getEpsilon2 () const { return e2_; }

  /** \brief Set the centre (world coordinates). */
  void setTranslation (const Eigen::Vector3d &translation) { translation_ = translation; }
  /** \brief Get the centre (world coordinates). */
  const Eigen::Vector3d &getTranslation () const { return translation_; }

  /** \brief Set the local-to-world rotation. */
  void setRotation (const Eigen::Matrix3d &rotation) { rotation_ = rotation; }
  /** \brief Get the local-to-world rotation. */
  const Eigen::Matrix3d &getRotation () const { return rotation_; }

  /** \brief Set the rotation from ZYZ Euler angles (phi, theta, psi). */
  void setEulerZYZ (const Eigen::Vector3d &angles) { rotation_ = rotationFromEulerZYZ (angles); }
  /** \brief Get the rotation as ZYZ Euler angles (phi, theta, psi). */
  Eigen::Vector3d getEulerZYZ () const { return eulerZYZFromRotation (rotation_); }

  /** \brief The local-to-world rigid transform. */
  Eigen::Isometry3d getPose () const;
  /** \brief Set translation and rotation from a rigid transform. */
  void setPose (const Eigen::Isometry3d &pose);

  /** \brief World point to the superquadric's local frame. */
  Eigen::Vector3d toLocal (const Eigen::Vector3d &world) const
  {
    return rotation_.transpose () * (world - translation_);
  }
  /** \brief Local point to world coordinates. */
  Eigen::Vector3d toWorld (const Eigen::Vector3d &local) const { return rotation_ * local + translation_; }

  /** \brief Natural logarithm of the inside-outside function at a world point, computed in log space so that
    * it is finite for points at the centre, on the axes and far away, for exponents down to 0.1.
    */
  double logInsideOutside (const Eigen::Vector3d &world) const;

  /** \brief The inside-outside function F at a world point (Eq. 2 with the x-y exponent e2/e1).
    * May be +Inf for points extremely far away with very small exponents; use logInsideOutside() there.
    */
  double insideOutside (const Eigen::Vector3d &world) const;

  /** \brief F^e1, the quantity of the Solina-Bajcsy cost (Eq. 4); finite wherever the point is finite. */
  double insideOutsidePowE1 (const Eigen::Vector3d &world) const;

  /** \brief Signed radial Euclidean distance: along the ray from the centre through the point, the distance
    * from the surface to the point, positive outside and negative inside: |p - c| (1 - F^(-e1/2)).
    */
  double signedRadialDistance (const Eigen::Vector3d &world) const;

  /** \brief Unsigned radial Euclidean distance of a world point to the surface. */
  double radialDistance (const Eigen::Vector3d &world) const;

  /** \brief Signed approximation of the Euclidean distance to the surface, positive outside. Where the ray from
    * the centre through the point meets the surface within about 37 degrees of the normal (cosine above 0.8), it
    * is the distance to the tangent plane there (the radial distance times the cosine). Elsewhere it is the
    * distance to the surface point found by taking the point's foot on that tangent plane back onto the surface
    * along its own ray. On a convex superquadric it is never below 0.8 times the Euclidean distance, never above
    * the radial distance, and agrees with the Euclidean distance to first order near the surface. The radial
    * distance alone overstates the distance wherever the surface is oblique to the ray: by up to a3/a1 near the
    * ends of an elongated part. The tangent-plane distance alone vanishes beyond a sharp edge.
    */
  double signedApproximateDistance (const Eigen::Vector3d &world) const;

  /** \brief Unsigned approximation of the Euclidean distance (see signedApproximateDistance()). */
  double approximateDistance (const Eigen::Vector3d &world) const;

  /** \brief Outward unit normal of the surface where the ray from the centre through \a world meets it (the
    * direction of the gradient of F, which is the same all along the ray); world coordinates. Computed in log
    * space (finite for exponents down to 0.1); the local z axis for the centre itself. */
  Eigen::Vector3d normalAt (const Eigen::Vector3d &world) const;

  /** \brief Point of the parametric surface (Eq. 1, signed powers) in world coordinates.
    * \param[in] eta latitude in [-pi/2, pi/2]
    * \param[in] omega longitude in [-pi, pi)
    */
  Eigen::Vector3d surfacePoint (double eta, double omega) const;

  /** \brief Outward unit normal of the surface at (eta, omega), in world coordinates. */
  Eigen::Vector3d surfaceNormal (double eta, double omega) const;

  /** \brief Volume enclosed by the surface (closed form with beta functions). */
  double volume () const;

  /** \brief Principal moments of inertia about the local x, y and z axes for unit density
    * (Jaklic & Solina 2003). The local axes are the principal axes.
    */
  Eigen::Vector3d principalMoments () const;

  /** \brief Index (0, 1 or 2) of the local axis of minimal inertia: the part's main axis. */
  int minimalInertiaAxisIndex () const;

  /** \brief Unit direction of the main (minimal-inertia) axis in world coordinates. */
  Eigen::Vector3d minimalInertiaAxis () const;

  /** \brief The two poles: where the main axis pierces the surface (centre +- a_k along the axis). */
  std::array<Eigen::Vector3d, 2> poles () const;

  /** \brief True when every parameter is finite, the sizes positive and the exponents positive. */
  bool isValid () const;

  /** \brief Human-readable one-line description. */
  std::string toString () const;

private:
  Eigen::Vector3d size_ {1.0, 1.0, 1.0};
  double e1_ {1.0};
  double e2_ {1.0};
  Eigen::Vector3d translation_ {Eigen::Vector3d::Zero ()};
  Eigen::Matrix3d rotation_ {Eigen::Matrix3d::Identity ()};
};

/** \brief log F at a point given in the superquadric's local frame (helper shared by fitting and sampling).
  * \param[in] local point in the local frame
  * \param[in] size semi-axes
  * \param[in] e1 north-south exponent
  * \param[in] e2 east-west exponent
  */
double
logInsideOutsideLocal (const Eigen::Vector3d &local, const Eigen::Vector3d &size, double e1, double e2);

/** \brief The approximate Euclidean distance of Superquadric::signedApproximateDistance() at a point given in the
  * superquadric's local frame (helper shared by the superquadric and the fitter's APPROXIMATE_DISTANCE cost).
  * \param[in] local point in the local frame (not the centre)
  * \param[in] radial its signed radial distance
  * \param[in] normal the unit outward normal where the ray from the centre through \a local meets the surface
  * \param[in] size semi-axes
  * \param[in] e1 north-south exponent
  * \param[in] e2 east-west exponent
  * \param[out] cosine the cosine between the ray and \a normal
  * \return the distance, signed like \a radial
  */
double
approximateDistanceLocal (const Eigen::Vector3d &local, double radial, const Eigen::Vector3d &normal,
                          const Eigen::Vector3d &size, double e1, double e2, double &cosine);

/** \brief Signed power sign(x) |x|^p, the "signed power" of the parametric superquadric surface. */
double
signedPow (double x, double p);

} // namespace superquadric
} // namespace pcl

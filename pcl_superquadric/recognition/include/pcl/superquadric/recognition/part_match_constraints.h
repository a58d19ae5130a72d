/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Size and shape of a superquadric along the minimal-inertia ordering (Krivic & Solina 2004, Sec. 2.5):
  * the principal moments about the local x, y, z axes are sorted in increasing order and a'_l is the semi-axis
  * along the axis of the l-th lowest moment (so a'_1 is the size along the main axis); e'_1 is e1 when the
  * lowest moment is about x or y and e2 when it is about z, e'_2 is the other exponent. The descriptor does not
  * depend on which local axis a fitter happened to align with the part.
  */
struct InertiaOrderedDescriptor
{
  /** \brief a'_1, a'_2, a'_3 (model units). */
  Eigen::Vector3d size {Eigen::Vector3d::Zero ()};
  /** \brief e'_1, e'_2. */
  Eigen::Vector2d shape {Eigen::Vector2d::Zero ()};
  /** \brief Local axis index of each a'_l (axis[0] is the main axis). */
  Eigen::Vector3i axis {0, 1, 2};
};

/** \brief The minimal-inertia-ordered descriptor of a superquadric (ties keep the local axis order). */
InertiaOrderedDescriptor
inertiaOrderedDescriptor (const Superquadric &model);

/** \brief The descriptor of a model part (its superquadric at any pose). */
InertiaOrderedDescriptor
inertiaOrderedDescriptor (const ModelPart &part);

/** \brief Which constraint rejected a match. */
enum class ConstraintFailure
{
  NONE,
  VOLUME,          ///< V_i
  EXTENDED_VOLUME, ///< V'_i
  SIZE,            ///< S_{i,l}
  SHAPE,           ///< H_{i,m}
  DISTANCE,        ///< D_ij
  EXTENT           ///< the search's object-size bound (not a model constraint)
};

/** \brief Outcome of a consistency check: the failed constraint (NONE when consistent) and, when asked for, a
  * human-readable reason such as "shape e'_1 = 0.1 not in [0.7, 1.3]". */
struct ConstraintCheck
{
  /** \brief The failed constraint; NONE when consistent. */
  ConstraintFailure failure {ConstraintFailure::NONE};
  /** \brief Human-readable reason (only when asked for; empty when consistent). */
  std::string reason;
  /** \brief True when every checked constraint holds. */
  bool ok () const { return failure == ConstraintFailure::NONE; }
};

/** \brief Per-scene-part quantities the unary constraints need, computed once per scene. */
struct ScenePartFeatures
{
  /** \brief The part's minimal-inertia-ordered size and shape. */
  InertiaOrderedDescriptor descriptor;
  /** \brief The part's volume (cloud units cubed). */
  double volume {0.0};
};

/** \brief Summed volume of the scene superquadrics whose centres lie within \a distance of the centre of part
  * \a index, the part itself included (the V'_i sum of Sec. 2.5).
  * \param[in] centres scene part centres
  * \param[in] volumes scene part volumes (index-aligned)
  * \param[in] index the candidate
  * \param[in] distance S_i
  * \param[in] usable parts that may contribute (empty = all)
  * \param[out] neighbours number of other parts within the distance
  */
double
extendedVolume (const std::vector<Eigen::Vector3d> &centres, const std::vector<double> &volumes, std::size_t index,
                double distance, const std::vector<bool> &usable, int &neighbours);

/** \brief The unary constraints V_i / V'_i, S_{i,l} and H_{i,m} of one model part for one scene part; absent
  * constraints are not checked.
  * \param[in] constraints the part's constraint set
  * \param[in] features the scene part's volume and ordered descriptor
  * \param[in] extended_volume_sum the V' sum (see extendedVolume()); used only with an extended_volume constraint
  * \param[in] neighbours parts other than the candidate within S_i: V' applies when > 0, else the plain volume
  * \param[in] explain fill ConstraintCheck::reason
  */
ConstraintCheck
checkUnaryConstraints (const PartConstraints &constraints, const ScenePartFeatures &features,
                       double extended_volume_sum, int neighbours, bool explain);

/** \brief One binary distance constraint D_ij on the distance between two matched scene part centres.
  * \param[in] constraint the constraint (the other part and the distance interval)
  * \param[in] distance the distance between the two scene parts' centres (cloud units)
  * \param[in] explain fill ConstraintCheck::reason
  * \return DISTANCE when the distance is outside the interval, else NONE */
ConstraintCheck
checkDistanceConstraint (const DistanceConstraint &constraint, double distance, bool explain);

/** \brief Dissimilarity (>= 0, 0 = identical) of a scene part to a model part, for best-first ordering: the
  * summed absolute log ratios of the ordered sizes plus the absolute differences of the ordered exponents. */
double
partDissimilarity (const InertiaOrderedDescriptor &model, const InertiaOrderedDescriptor &scene);

} // namespace superquadric
} // namespace pcl

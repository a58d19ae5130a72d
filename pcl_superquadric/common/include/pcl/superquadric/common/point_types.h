/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cstdint>

namespace pcl
{
namespace superquadric
{
/** \brief Kind of part stored in a PointSuperquadric (the \c model_type field). */
enum class PartModelType : std::uint32_t
{
  /** \brief A superquadric: x y z centre, a1 a2 a3 sizes, e1 e2 shape, phi theta psi ZYZ rotation. */
  SUPERQUADRIC = 0,
  /** \brief A plane patch: x y z a point of the patch (centroid), the rotation's local z axis is the normal, a1 a2 the
    * half extents of the patch along local x and y, a3 = e1 = e2 = 0. */
  PLANE = 1
};
} // namespace superquadric

/** \brief One part of a part-level scene description, storable in a PCD file like any point.
  *
  * PCD fields: x y z (centre) a1 a2 a3 e1 e2 phi theta psi (ZYZ, radians) label (part id, matching the
  * \c label of a segmented cloud) support (number of supporting points) fit_error (RMS radial distance of
  * the supporting points) model_type (0 = superquadric, 1 = plane; see PartModelType).
  * Because x y z are the centre, pcl_viewer and PCL's loaders read such files as ordinary clouds.
  */
struct EIGEN_ALIGN16 PointSuperquadric
{
  PCL_ADD_POINT4D;
  float a1;
  float a2;
  float a3;
  float e1;
  float e2;
  float phi;
  float theta;
  float psi;
  std::uint32_t label;
  std::uint32_t support;
  float fit_error;
  std::uint32_t model_type;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

} // namespace pcl

POINT_CLOUD_REGISTER_POINT_STRUCT (pcl::PointSuperquadric,
                                   (float, x, x) (float, y, y) (float, z, z)
                                   (float, a1, a1) (float, a2, a2) (float, a3, a3)
                                   (float, e1, e1) (float, e2, e2)
                                   (float, phi, phi) (float, theta, theta) (float, psi, psi)
                                   (std::uint32_t, label, label) (std::uint32_t, support, support)
                                   (float, fit_error, fit_error) (std::uint32_t, model_type, model_type))

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric_part.h>

#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Load a superquadric PCD file (docs/formats/superquadric_pcd_format.md), validating every part (finite
  * values, positive sizes, exponents in (0, 10], the required fields present).
  * \param[in] path file name
  * \param[out] parts the parts, in file order
  * \param[out] error the reason, when false is returned
  * \return true on success
  */
bool
loadSuperquadricPCD (const std::string &path, std::vector<SuperquadricPart> &parts, std::string &error);

/** \brief Save parts as a binary_compressed superquadric PCD file (docs/formats/superquadric_pcd_format.md),
  * atomically (temporary file, then rename), so a failure never leaves a half-written or clobbered file.
  * \return true on success; \a error says why otherwise
  */
bool
saveSuperquadricPCD (const std::string &path, const std::vector<SuperquadricPart> &parts, std::string &error);

} // namespace superquadric
} // namespace pcl

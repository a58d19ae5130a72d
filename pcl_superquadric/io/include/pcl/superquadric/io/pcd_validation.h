/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <string>

namespace pcl
{
namespace superquadric
{
/** \brief Checks a PCD file's header and size before it is handed to PCL's reader, which can crash on garbage.
  *
  * Verifies that the header has FIELDS, SIZE, TYPE (and COUNT) lines of matching length with valid entries,
  * its lines at most once each in the format's order (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT,
  * VIEWPOINT, POINTS, DATA; PCL's reader overruns its buffer on some others), WIDTH x HEIGHT = POINTS, a known
  * DATA kind, and that a binary file holds all the data the header announces.
  * \param[in] path the file
  * \param[out] error the reason when false is returned
  * \return true when the file looks like a complete PCD file
  */
bool
validatePCDFile (const std::string &path, std::string &error);

} // namespace superquadric
} // namespace pcl

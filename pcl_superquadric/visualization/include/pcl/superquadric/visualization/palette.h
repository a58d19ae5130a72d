/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <array>
#include <cstdint>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
/** \brief 8-bit RGB colour. */
using Color8 = std::array<std::uint8_t, 3>;

/** \brief Number of distinct colours of the label palette (labels wrap around after this many). */
constexpr std::uint32_t kLabelPaletteSize = 20;

/** \brief Fixed, deterministic colour of a label, shared by cloud points and parts so that a part and its
  * supporting points get the same colour.
  * \param[in] label segment / part label; 0 (unlabelled) is grey, label l > 0 is palette entry
  *            (l - 1) mod kLabelPaletteSize (saturated colours, none of them grey, white or black)
  */
Color8
labelColor (std::uint32_t label);

/** \brief Colour map used for depth colouring (perceptually ordered, dark purple-blue near, yellow far).
  * \param[in] t position in [0, 1]; clamped
  */
Color8
depthColor (double t);

} // namespace visualization
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/visualization/palette.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace
{
// Saturated, mutually distinct colours (ColorBrewer Set1 / Dark2 and Tableau-like); no grey, white or black,
// so that label 0 (grey) and the background stay distinguishable from every part.
const Color8 kPalette[kLabelPaletteSize] = {
    {228, 26, 28},   {55, 126, 184},  {77, 175, 74},   {152, 78, 163},  {255, 127, 0},
    {166, 86, 40},   {247, 129, 191}, {0, 170, 170},   {188, 189, 34},  {31, 60, 160},
    {214, 39, 120},  {27, 158, 119},  {217, 95, 2},    {117, 112, 179}, {102, 166, 30},
    {230, 171, 2},   {140, 20, 60},   {0, 110, 70},    {90, 200, 250},  {200, 60, 230}};

const Color8 kUnlabelled = {150, 150, 150};

// Viridis control points.
const double kDepthMap[5][3] = {
    {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
} // namespace

Color8
labelColor (std::uint32_t label)
{
  if (label == 0)
    return kUnlabelled;
  return kPalette[(label - 1) % kLabelPaletteSize];
}

Color8
depthColor (double t)
{
  if (!std::isfinite (t))
    t = 0.0;
  t = std::clamp (t, 0.0, 1.0) * 4.0;
  const int i = std::min (static_cast<int> (t), 3);
  const double f = t - i;
  Color8 c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t> (std::lround ((1.0 - f) * kDepthMap[i][k] + f * kDepthMap[i + 1][k]));
  return c;
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Noise estimation of recover-and-select: noise of the range image from quadric height fields on small windows,
 * the spacing of neighbouring points, the seeds' residuals.
 */
#include "recover_and_select_detail.h"

#include <Eigen/Eigenvalues>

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
/** The median of \a v (reordered), 0 when it is empty. */
double
median (std::vector<double> &v)
{
  if (v.empty ())
    return 0.0;
  std::nth_element (v.begin (), v.begin () + v.size () / 2, v.end ());
  return v[v.size () / 2];
}
} // namespace

/** Noise of the range image: the RMS residual of quadric height fields z = f(x, y) (in each window's principal
  * frame, so that curvature is not counted as noise) fitted to (2r+1)^2 windows of valid points without depth
  * jumps, every \a step pixels; returns the residuals, sorted. */
std::vector<double>
windowNoise (const OrganizedPoints &grid, int radius, int step, double max_step)
{
  std::vector<std::pair<int, int>> origins;
  for (int v = radius; v + radius < grid.height; v += step)
    for (int u = radius; u + radius < grid.width; u += step)
      origins.emplace_back (u, v);
  std::vector<double> residual (origins.size (), -1.0);
#pragma omp parallel for schedule(static)
  for (std::size_t w = 0; w < origins.size (); ++w)
  {
    const int u0 = origins[w].first, v0 = origins[w].second;
    const int side = 2 * radius + 1;
    Eigen::Matrix3Xd pts (3, side * side);
    int count = 0;
    bool ok = true;
    for (int dv = -radius; dv <= radius && ok; ++dv)
      for (int du = -radius; du <= radius && ok; ++du)
      {
        const int j = (v0 + dv) * grid.width + (u0 + du);
        ok = grid.valid[j] != 0;
        if (ok && du > -radius && (grid.points[j] - grid.points[j - 1]).norm () > max_step)
          ok = false;
        if (ok && dv > -radius && (grid.points[j] - grid.points[j - grid.width]).norm () > max_step)
          ok = false;
        if (ok)
          pts.col (count++) = grid.points[j];
      }
    if (!ok)
      continue;
    const Eigen::Vector3d centre = pts.rowwise ().mean ();
    const Eigen::Matrix3Xd c = pts.colwise () - centre;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (c * c.transpose ());
    const Eigen::Matrix3Xd local = eig.eigenvectors ().transpose () * c; // row 0: along the normal
    Eigen::MatrixXd a (count, 6);
    for (int i = 0; i < count; ++i)
    {
      const double x = local (2, i), y = local (1, i);
      a.row (i) << 1.0, x, y, x * x, x * y, y * y;
    }
    const Eigen::VectorXd z = local.row (0).transpose ();
    const Eigen::VectorXd coef = a.colPivHouseholderQr ().solve (z);
    residual[w] = std::sqrt ((a * coef - z).squaredNorm () / std::max (1, count - 6));
  }
  residual.erase (std::remove_if (residual.begin (), residual.end (), [] (double r) { return !(r >= 0.0); }),
                  residual.end ());
  std::sort (residual.begin (), residual.end ());
  return residual;
}

/** Median spacing of horizontally neighbouring valid points (every 4th row and column). */
double
neighbourSpacing (const OrganizedPoints &grid)
{
  std::vector<double> gaps;
  for (int v = 0; v < grid.height; v += 4)
    for (int u = 0; u + 1 < grid.width; u += 4)
    {
      const int i = v * grid.width + u;
      if (grid.valid[i] && grid.valid[i + 1])
        gaps.push_back ((grid.points[i] - grid.points[i + 1]).norm ());
    }
  return median (gaps);
}

/** Median residual of the plane fits to the seed windows. */
double
seedResidual (const std::vector<Description> &seeds)
{
  std::vector<double> residuals;
  for (const Description &d : seeds)
    residuals.push_back (d.rms);
  return median (residuals);
}

} // namespace detail
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/part_model_families.h>

#include <pcl/console/print.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace pcl
{
namespace superquadric
{
SuperquadricPart
SuperquadricPartModel::toPart () const
{
  SuperquadricPart part;
  part.model = model_;
  part.type = PartModelType::SUPERQUADRIC;
  return part;
}

std::unique_ptr<PartModel>
SuperquadricFamily::fit (const Eigen::Matrix3Xd &points, const PartModel *previous) const
{
  const SuperquadricFitter fitter (options_);
  const auto *warm = dynamic_cast<const SuperquadricPartModel *> (previous);
  const FitResult result = warm ? fitter.fit (points, warm->getSuperquadric ()) : fitter.fit (points);
  if (!result.success)
    return nullptr;
  return std::make_unique<SuperquadricPartModel> (result.model);
}

std::unique_ptr<PartModel>
SuperquadricFamily::refineModel (const Eigen::Matrix3Xd &points, const PartModel &previous,
                                 const PartView *view) const
{
  const auto *warm = dynamic_cast<const SuperquadricPartModel *> (&previous);
  if (!warm)
    return fit (points, nullptr);
  FitOptions options = finalFitOptions (options_);
  options.depth_prior_weight = view ? depth_prior_weight_ : 0.0;
  options.depth_prior_ratio = depth_prior_ratio_;
  SuperquadricFitter fitter (options);
  if (view)
    fitter.setViewPoint (view->view_point);
  const FitResult result = fitter.fitWithRestarts (points, warm->getSuperquadric ());
  if (!result.success)
    return nullptr;
  return std::make_unique<SuperquadricPartModel> (result.model);
}

namespace
{
/** True when \a value lies in [low, high], or in (low, high] when \a low_open; else a PCL_ERROR naming \a setter and
  * the value \a kept. */
bool
acceptable (const char *setter, const char *what, double value, double low, bool low_open, double high, double kept)
{
  if ((low_open ? value > low : value >= low) && value <= high)
    return true;
  PCL_ERROR ("[pcl::superquadric::SuperquadricFamily::%s] the %s must be in %c%g, %g], got %g; kept %g.\n", setter, what,
             low_open ? '(' : '[', low, high, value, kept);
  return false;
}
} // namespace

void
SuperquadricFamily::setDepthPriorWeight (double weight)
{
  if (acceptable ("setDepthPriorWeight", "weight", weight, 0.0, false, kMaxDepthPriorWeight, depth_prior_weight_))
    depth_prior_weight_ = weight;
}

void
SuperquadricFamily::setDepthPriorRatio (double ratio)
{
  if (acceptable ("setDepthPriorRatio", "ratio", ratio, 0.0, true, 100.0, depth_prior_ratio_))
    depth_prior_ratio_ = ratio;
}

SuperquadricPart
PlanePartModel::toPart () const
{
  SuperquadricPart part;
  part.type = PartModelType::PLANE;
  // Rotation columns: in-plane x, in-plane y, normal (right-handed); a1, a2 the half extents; a3 = e1 = e2 = 0.
  part.model = Superquadric (Eigen::Vector3d (half_extents_[0], half_extents_[1], 0.0), 0.0, 0.0, centre_, axes_);
  return part;
}

std::unique_ptr<PartModel>
PlaneFamily::fit (const Eigen::Matrix3Xd &points, const PartModel *) const
{
  if (points.cols () < static_cast<Eigen::Index> (minimumPoints ()) || !points.allFinite ())
    return nullptr;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centre;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (centred * centred.transpose () /
                                                            static_cast<double> (points.cols ()));
  const Eigen::Vector3d ev = eig.eigenvalues (); // ascending
  // Coincident or collinear points do not define a plane.
  if (!(ev[2] > 0.0) || ev[1] <= 1e-12 * ev[2])
    return nullptr;
  Eigen::Matrix3d axes;
  axes.col (0) = eig.eigenvectors ().col (2);
  axes.col (1) = eig.eigenvectors ().col (1);
  axes.col (2) = axes.col (0).cross (axes.col (1)).normalized ();
  // Deterministic orientation: the normal's largest component positive.
  Eigen::Index k;
  axes.col (2).cwiseAbs ().maxCoeff (&k);
  if (axes (k, 2) < 0.0)
  {
    axes.col (2) = -axes.col (2);
    axes.col (1) = -axes.col (1);
  }
  const Eigen::Matrix<double, 2, Eigen::Dynamic> in_plane = axes.leftCols<2> ().transpose () * centred;
  const Eigen::Vector2d half = 0.5 * (in_plane.rowwise ().maxCoeff () - in_plane.rowwise ().minCoeff ());
  const Eigen::Vector2d mid = 0.5 * (in_plane.rowwise ().maxCoeff () + in_plane.rowwise ().minCoeff ());
  return std::make_unique<PlanePartModel> (centre + axes.leftCols<2> () * mid, axes, half);
}

std::unique_ptr<PartModel>
makePartModel (const SuperquadricPart &part)
{
  if (part.type == PartModelType::PLANE)
  {
    const Eigen::Vector3d &a = part.model.getSize ();
    if (!part.model.getTranslation ().allFinite () || !part.model.getRotation ().allFinite () ||
        !(a[0] >= 0.0 && a[1] >= 0.0))
      return nullptr;
    return std::make_unique<PlanePartModel> (part.model.getTranslation (), part.model.getRotation (), a.head<2> ());
  }
  if (!part.model.isValid ())
    return nullptr;
  return std::make_unique<SuperquadricPartModel> (part.model);
}

} // namespace superquadric
} // namespace pcl

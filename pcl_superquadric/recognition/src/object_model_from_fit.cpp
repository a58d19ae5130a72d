/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
namespace
{
bool
positiveFinite (double v)
{
  return v > 0.0 && std::isfinite (v);
}
} // namespace

bool
makeSinglePartModel (const Superquadric &fit, double fit_rms, const SinglePartModelOptions &options,
                     ObjectModel &model, std::string &error)
{
  if (!fit.isValid ())
  {
    error = "the fitted superquadric has a non-finite or non-positive parameter";
    return false;
  }
  if (fit.getEpsilon1 () > 2.0 || fit.getEpsilon2 () > 2.0)
  {
    error = "the fitted shape exponents must be in (0, 2] for an object model";
    return false;
  }
  if (!(fit_rms >= 0.0) || !std::isfinite (fit_rms))
  {
    error = "the fit's RMS distance must be a finite number >= 0";
    return false;
  }
  if (options.name.empty () || options.part_name.empty ())
  {
    error = "the object and part names must not be empty";
    return false;
  }
  if (options.units != "mm" && options.units != "cm" && options.units != "m")
  {
    error = "units must be mm, cm or m";
    return false;
  }
  if (!positiveFinite (options.size_margin) || !positiveFinite (options.shape_margin) ||
      !positiveFinite (options.fit_error_factor) || !(options.extended_distance_factor >= 0.0) ||
      !std::isfinite (options.extended_distance_factor) || !(options.min_fit_error_fraction >= 0.0) ||
      !std::isfinite (options.min_fit_error_fraction))
  {
    error = "margins and factors must be finite, positive (extended distance and minimal fit error: >= 0)";
    return false;
  }

  ObjectModel m;
  m.name = options.name;
  m.units = options.units;
  ModelPart part;
  part.name = options.part_name;
  part.size = fit.getSize ();
  part.e1 = fit.getEpsilon1 ();
  part.e2 = fit.getEpsilon2 ();
  m.parts.push_back (part);
  m.central_part = part.name;
  m.search_order = {part.name};

  const InertiaOrderedDescriptor d = inertiaOrderedDescriptor (fit);
  const double k = 1.0 + options.size_margin;
  const double volume = Superquadric (part.size, part.e1, part.e2).volume ();
  PartConstraints c;
  c.volume = Interval {volume / (k * k * k), volume * k * k * k};
  for (int l = 0; l < 3; ++l)
    c.size[l] = Interval {d.size[l] / k, d.size[l] * k};
  for (int l = 0; l < 2; ++l)
    c.shape[l] = Interval {std::max (0.0, d.shape[l] - options.shape_margin), d.shape[l] + options.shape_margin};
  if (options.extended_distance_factor > 0.0)
  {
    c.extended_volume = c.volume;
    c.extended_distance = options.extended_distance_factor * d.size.maxCoeff ();
  }
  m.constraints[part.name] = c;
  m.verification.min_real_matches = 1;
  m.verification.max_fit_error =
      std::max (options.fit_error_factor * fit_rms, options.min_fit_error_fraction * d.size.minCoeff ());
  if (!(m.verification.max_fit_error > 0.0))
  {
    error = "the verification threshold E would be 0 (a perfect fit and min_fit_error_fraction 0)";
    return false;
  }
  model = m;
  return true;
}

} // namespace superquadric
} // namespace pcl

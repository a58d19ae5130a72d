/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/common/superquadric.h>

#include <string>

namespace pcl
{
namespace superquadric
{
/** \brief How makeSinglePartModel() turns a fitted superquadric into a one-part object model. Margins are
  * documented in docs/object_model_format.md ("One-part models from a fit").
  */
struct SinglePartModelOptions
{
  /** Object name (non-empty). */
  std::string name {"object"};
  /** Name of the one part (non-empty). */
  std::string part_name {"body"};
  /** Length unit of the fit: "mm", "cm" or "m". */
  std::string units {"m"};
  /** Relative size margin m > 0: each ordered size a'_l gets [a'_l / (1 + m), a'_l (1 + m)] and the volume
    * [V / (1 + m)^3, V (1 + m)^3]. The default 0.5 is about as wide as the paper's Table 2 intervals (the head's
    * a'_1 = 10 mm: [6.5, 15]): a part seen from another side, or partly merged or cut by the segmentation, is
    * fitted with other sizes. */
  double size_margin {0.5};
  /** Absolute shape margin (> 0) on e'_1, e'_2: [e' - margin, e' + margin], clamped below at 0 (the paper's
    * head: e = 0.7, 1.0 -> [0.5, 1.4], [0.4, 1.5]). */
  double shape_margin {0.5};
  /** Extended volume V': S_i = this factor x the largest semi-axis (0 = no V' constraint); the range is the
    * volume interval. */
  double extended_distance_factor {1.0};
  /** Verification E = this factor x the fit's RMS radial distance ... */
  double fit_error_factor {3.0};
  /** ... and at least this fraction of the smallest semi-axis (the scene's view differs from the model's). */
  double min_fit_error_fraction {0.05};
};

/** \brief A one-part object model (P = 1, no joints) from a superquadric fitted to an object's cloud: the part's
  * size and shape are the fit's (its local frame), the constraints V, V', S, H are intervals around the fit's
  * minimal-inertia-ordered descriptor with the margins of \a options, and the verification threshold E follows
  * the fit's RMS radial distance.
  * \param[in] fit the fitted superquadric (any pose; only size and shape are used)
  * \param[in] fit_rms RMS radial distance of the fit (>= 0, model units)
  * \param[in] options names, units and margins
  * \param[out] model the model (unchanged on failure); toJson() writes it
  * \param[out] error the reason when false is returned
  * \return false for an invalid fit or option
  */
bool
makeSinglePartModel (const Superquadric &fit, double fit_rms, const SinglePartModelOptions &options,
                     ObjectModel &model, std::string &error);

} // namespace superquadric
} // namespace pcl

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
/** \brief How makeSinglePartModel() turns a fitted superquadric into a one-part object model. The margins are
  * described in docs/formats/object_model_format.md#one-part-models-from-a-fit.
  */
struct SinglePartModelOptions
{
  /** \brief Object name (non-empty). Default "object". */
  std::string name {"object"};
  /** \brief Name of the one part (non-empty). Default "body". */
  std::string part_name {"body"};
  /** \brief Length unit of the fit: "mm", "cm" or "m". Default "m". */
  std::string units {"m"};
  /** \brief Relative size margin m: each ordered size a'_l gets [a'_l / (1 + m), a'_l (1 + m)] and the volume
    * [V / (1 + m)^3, V (1 + m)^3], so that a part seen from another side, or partly merged or cut by the
    * segmentation, still matches. Default 0.5, about as wide as the paper's Table 2 intervals (the head's
    * a'_1 = 10 mm: [6.5, 15]); > 0. */
  double size_margin {0.5};
  /** \brief Absolute shape margin on e'_1, e'_2: [e' - margin, e' + margin], clamped below at 0 (the paper's
    * head: e = 0.7, 1.0 -> [0.5, 1.4], [0.4, 1.5]). Default 0.5; > 0. */
  double shape_margin {0.5};
  /** \brief Extended volume V': S_i = this factor x the largest semi-axis, with the volume interval as its range.
    * Default 1.0; >= 0, 0 = no V' constraint. */
  double extended_distance_factor {1.0};
  /** \brief Verification threshold E = max (this factor x the fit's RMS radial distance, min_fit_error_fraction x
    * the smallest semi-axis). Default 3.0; > 0. */
  double fit_error_factor {3.0};
  /** \brief The floor of E, as a fraction of the smallest semi-axis (the scene's view differs from the model's).
    * Default 0.05; >= 0. */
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

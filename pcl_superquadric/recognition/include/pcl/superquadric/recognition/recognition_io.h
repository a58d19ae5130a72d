/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>

#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Detections as JSON text (the format of pcl_sq_recognize -o, docs/recognition.md#the-tool):
  * {"detections": [{"model": NAME, "score": S, "real_matches": N, "free_space": F or null,
  *                  "up_angle_deg": A or null,
  *                  "matches": [{"model_part": NAME, "scene_part": LABEL or null, "scene_parts": [LABELS]}],
  *                  "pose": [16 numbers, the 4x4 matrix row-major],
  *                  "parts": [{"model_part": NAME, "a": [3], "e": [2], "t": [3], "euler_zyz": [3 radians],
  *                             "error": E or null, "free_space": F or null}]}]}
  * "scene_parts" appears only for a group of scene parts matched as one; null stands for a wildcard, or for a
  * quantity not judged or not measured.
  * \param[in] detections the accepted hypotheses (InterpretationTreeRecognition::recognize())
  */
std::string
detectionsToJson (const std::vector<RecognitionHypothesis> &detections);

/** \brief Write detectionsToJson() to a file atomically.
  * \param[in] path the output file
  * \param[in] detections the accepted hypotheses
  * \param[out] error the reason when false is returned
  * \return false when the file could not be written (nothing is replaced then) */
bool
saveDetectionsJson (const std::string &path, const std::vector<RecognitionHypothesis> &detections,
                    std::string &error);

} // namespace superquadric
} // namespace pcl

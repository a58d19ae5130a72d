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
/** \brief Detections as JSON text:
  * {"detections": [{"model": NAME, "score": S, "real_matches": N,
  *                  "matches": [{"model_part": NAME, "scene_part": LABEL or null}],
  *                  "pose": [16 numbers, the 4x4 matrix row-major],
  *                  "parts": [{"model_part": NAME, "a": [3], "e": [2], "t": [3], "euler_zyz": [3 radians],
  *                             "error": E or null}]}]}
  */
std::string
detectionsToJson (const std::vector<RecognitionHypothesis> &detections);

/** \brief Write detectionsToJson() to a file atomically; on failure returns false with \a error set. */
bool
saveDetectionsJson (const std::string &path, const std::vector<RecognitionHypothesis> &detections,
                    std::string &error);

} // namespace superquadric
} // namespace pcl

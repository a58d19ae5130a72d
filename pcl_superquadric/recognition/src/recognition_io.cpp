/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/recognition/recognition_io.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include <fstream>

namespace pcl
{
namespace superquadric
{
std::string
detectionsToJson (const std::vector<RecognitionHypothesis> &detections)
{
  using json = nlohmann::ordered_json;
  json list = json::array ();
  for (const RecognitionHypothesis &h : detections)
  {
    json matches = json::array ();
    for (const PartMatch &m : h.matches)
    {
      json match = {{"model_part", m.model_part},
                    {"scene_part", m.scene_label ? json (*m.scene_label) : json (nullptr)}};
      if (m.scene_labels.size () > 1)
        match["scene_parts"] = m.scene_labels; // a group of scene parts matched as one
      matches.push_back (match);
    }
    json pose = json::array ();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        pose.push_back (h.pose (r, c));
    json parts = json::array ();
    for (std::size_t i = 0; i < h.parts.size (); ++i)
    {
      const Superquadric &sq = h.parts[i];
      const Eigen::Vector3d t = sq.getTranslation ();
      const Eigen::Vector3d zyz = sq.getEulerZYZ ();
      const double error = i < h.part_errors.size () ? h.part_errors[i] : -1.0;
      const double free_space = i < h.part_free_space.size () ? h.part_free_space[i] : -1.0;
      parts.push_back ({{"model_part", i < h.matches.size () ? h.matches[i].model_part : std::string ()},
                        {"a", {sq.getSize ()[0], sq.getSize ()[1], sq.getSize ()[2]}},
                        {"e", {sq.getEpsilon1 (), sq.getEpsilon2 ()}},
                        {"t", {t[0], t[1], t[2]}},
                        {"euler_zyz", {zyz[0], zyz[1], zyz[2]}},
                        {"error", error >= 0.0 ? json (error) : json (nullptr)},
                        {"free_space", free_space >= 0.0 ? json (free_space) : json (nullptr)}});
    }
    list.push_back ({{"model", h.model_name},
                     {"score", h.score},
                     {"real_matches", h.real_matches},
                     {"free_space", h.free_space >= 0.0 ? json (h.free_space) : json (nullptr)},
                     {"up_angle_deg", h.up_angle >= 0.0 ? json (h.up_angle * 180.0 / M_PI) : json (nullptr)},
                     {"matches", matches},
                     {"pose", pose},
                     {"parts", parts}});
  }
  json root;
  root["detections"] = list;
  return root.dump (2) + "\n";
}

bool
saveDetectionsJson (const std::string &path, const std::vector<RecognitionHypothesis> &detections,
                    std::string &error)
{
  const std::string text = detectionsToJson (detections);
  return writeTextFileAtomically (path, text, error);
}

} // namespace superquadric
} // namespace pcl

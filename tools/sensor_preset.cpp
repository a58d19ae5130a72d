/*
 * The segmenting tools' sensor preset (see sensor_preset.h).
 */
#include "sensor_preset.h"
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <string>

namespace pcl_sq_tools
{
void
addSensorPresetOption (OptionTable &table, std::string &name)
{
  const auto kinect = pcl::superquadric::RecoverAndSelectParameters::forKinect ();
  table.custom ("-sensor", "S",
                "auto: estimate the threshold; kinect: -threshold " + formatDefault (kinect.distance_threshold) +
                    " -smooth " + std::to_string (kinect.smooth_radius) + " (metres)",
                "auto", [&name] (const std::string &text, std::string &why) {
                  if (text != "auto" && text != "kinect")
                  {
                    why = "must be 'auto' or 'kinect', got '" + text + "'";
                    return false;
                  }
                  name = text;
                  return true;
                });
}

SensorPreset
sensorPreset (const std::string &name, bool given)
{
  SensorPreset preset;
  preset.given = given;
  if (name == "kinect")
  {
    const auto kinect = pcl::superquadric::RecoverAndSelectParameters::forKinect ();
    preset.name = "kinect";
    preset.threshold = kinect.distance_threshold;
    preset.smooth = kinect.smooth_radius;
  }
  return preset;
}
} // namespace pcl_sq_tools

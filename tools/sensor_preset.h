/*
 * The segmenting tools' sensor preset (-sensor auto|kinect): the segmentation's distance threshold and smoothing of
 * quantised depth for a kind of sensor, overridden by -threshold and -smooth where those are given. Shared by
 * pcl_sq_segment, pcl_sq_recognize (raw range images) and pcl_sq_learn_model (its own segmentation).
 */
#pragma once

#include <string>

namespace pcl_sq_tools
{
class OptionTable;

/** What -sensor sets. */
struct SensorPreset
{
  /** "auto" or "kinect". */
  const char *name {"auto"};
  /** The distance threshold (0 = estimate from the cloud). */
  double threshold {0.0};
  /** The smoothing radius of quantised depth (0 = off). */
  int smooth {0};
  /** True when -sensor was given. */
  bool given {false};
};

/** Adds -sensor auto|kinect to \a table, its value read into \a name (checked). */
void
addSensorPresetOption (OptionTable &table, std::string &name);

/** The preset that -sensor \a name stands for (\a given: whether -sensor was on the command line). */
SensorPreset
sensorPreset (const std::string &name, bool given);
} // namespace pcl_sq_tools

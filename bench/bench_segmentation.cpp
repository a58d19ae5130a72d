/*
 * Benchmarks of recover-and-select segmentation (SuperquadricSegmentation, both cores):
 *  - the bundled complex scan data/scans/complex_scene02.pcd (450 x 450, two figurines among clutter, 39 regions);
 *  - a 640 x 480 mOSD Kinect frame (../shared/data/real/mOSD/learn/learn0.pcd, 1 cm threshold; skipped if absent);
 *  - a simulated 640 x 480 Kinect scan of a person 3.3 m away (data/scenes/person_kinect.json, 1 cm threshold), as
 *    scanned and with the smoothing of quantised depth (radius 3);
 *  - simulated scans of N objects (superquadrics and boxes, 12-25 mm) on a table at W x W pixels: how the time grows
 *    with the image size (N = 30, W = 150, 225, 300, 450, 600) and with the number of parts (W = 450, N = 10, 30,
 *    60).
 */
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <benchmark/benchmark.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace sq = pcl::superquadric;

namespace
{
pcl::PointCloud<pcl::PointXYZ>::Ptr
loadOrEmpty (const std::string &path)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (!std::ifstream (path).good () || pcl::io::loadPCDFile (path, *cloud) != 0)
    cloud->clear ();
  return cloud;
}

/** N objects on a table in a 20 cm work space, seen by a W x W sensor (fixed seed). */
pcl::PointCloud<pcl::PointXYZ>::Ptr
simulated (int width, int objects)
{
  std::mt19937 rng (17);
  std::uniform_real_distribution<double> size (6.0, 12.0), pos (-90.0, 90.0), angle (0.0, 180.0), e (0.1, 1.0);
  std::ostringstream json;
  json << R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 5,)"
       << R"("noise": {"range_sigma": 0.2}, "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],)"
       << R"("sensor": {"width": )" << width << R"(, "height": )" << width << "}, \"superquadrics\": [";
  // A coarse grid of slots keeps the objects apart.
  const int side = static_cast<int> (std::ceil (std::sqrt (objects)));
  for (int i = 0; i < objects; ++i)
  {
    const double a1 = size (rng), a2 = size (rng), a3 = size (rng);
    const double x = -90.0 + 180.0 * ((i % side) + 0.5) / side, y = -90.0 + 180.0 * ((i / side) + 0.5) / side;
    json << (i ? "," : "") << "{\"a\": [" << a1 << "," << a2 << "," << a3 << "], \"e\": [" << e (rng) << ","
         << e (rng) << "], \"t\": [" << x << "," << y << "," << a3 << "], \"euler_zyz_deg\": [" << angle (rng)
         << ", 0, 0]}";
  }
  json << "]}";
  sq::SceneDescription scene;
  std::string error;
  sq::ScanResult scan;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (!sq::parseSceneDescription (json.str (), ".", scene, error) || !sq::renderScene (scene, scan, error))
    return cloud;
  pcl::copyPointCloud (scan.cloud, *cloud);
  return cloud;
}

/** Resets the process's peak resident set size (Linux >= 4.0: /proc/self/clear_refs "5"); false where unsupported. */
bool
resetPeakMemory ()
{
  std::ofstream clear ("/proc/self/clear_refs");
  return static_cast<bool> (clear << "5") && static_cast<bool> (clear.flush ());
}

/** The process's peak resident set size since the last reset, MB (VmHWM of /proc/self/status); -1 if unknown. */
double
peakMemoryMB ()
{
  std::ifstream status ("/proc/self/status");
  std::string line;
  while (std::getline (status, line))
    if (line.rfind ("VmHWM:", 0) == 0)
      return std::stod (line.substr (6)) / 1024.0; // kB
  return -1.0;
}

void
segment (benchmark::State &state, const pcl::PointCloud<pcl::PointXYZ>::Ptr &cloud, double threshold,
         int smoothing_radius = 0)
{
  if (cloud->empty ())
  {
    state.SkipWithError ("input not available");
    return;
  }
  std::size_t parts_found = 0;
  const bool peak_known = resetPeakMemory ();
  for (auto _ : state)
  {
    sq::SuperquadricSegmentation<pcl::PointXYZ> seg;
    seg.setInputCloud (cloud);
    seg.setDistanceThreshold (threshold);
    seg.setSmoothingRadius (smoothing_radius);
    std::vector<pcl::PointIndices> clusters;
    std::vector<sq::SuperquadricPart> parts;
    if (!seg.segment (clusters, parts))
    {
      state.SkipWithError ("segmentation failed");
      return;
    }
    parts_found = parts.size ();
  }
  state.counters["parts"] = static_cast<double> (parts_found);
  state.counters["pixels"] = static_cast<double> (cloud->size ());
  // Peak resident memory of the whole process during the run (the input cloud included).
  if (peak_known)
    state.counters["peak_MB"] = peakMemoryMB ();
}

void
BM_BundledComplexScan (benchmark::State &state)
{
  static const auto cloud = loadOrEmpty (std::string (PCL_SQ_SOURCE_DIR) + "/data/scans/complex_scene02.pcd");
  segment (state, cloud, 0.0);
}

void
BM_MOSDFrame (benchmark::State &state)
{
  static const auto cloud =
      loadOrEmpty (std::string (PCL_SQ_SOURCE_DIR) + "/../shared/data/real/mOSD/learn/learn0.pcd");
  segment (state, cloud, 0.01);
}

/** The scan of a scene file (empty when it cannot be loaded or scanned). */
pcl::PointCloud<pcl::PointXYZ>::Ptr
scanned (const std::string &path)
{
  sq::SceneDescription scene;
  sq::ScanResult scan;
  std::string error;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (sq::loadSceneDescription (path, scene, error) && sq::renderScene (scene, scan, error))
    pcl::copyPointCloud (scan.cloud, *cloud); // with the sensor pose
  return cloud;
}

void
BM_KinectPerson (benchmark::State &state)
{
  static const auto cloud = scanned (std::string (PCL_SQ_SOURCE_DIR) + "/data/scenes/person_kinect.json");
  segment (state, cloud, 0.01, static_cast<int> (state.range (0)));
}

void
BM_Simulated (benchmark::State &state)
{
  const auto cloud = simulated (static_cast<int> (state.range (0)), static_cast<int> (state.range (1)));
  segment (state, cloud, 0.0);
}
} // namespace

BENCHMARK (BM_BundledComplexScan)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (1);
BENCHMARK (BM_MOSDFrame)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (1);
BENCHMARK (BM_KinectPerson)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (1)->Arg (0)->Arg (3);
BENCHMARK (BM_Simulated)
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ()
    ->Iterations (1)
    ->Args ({150, 30})
    ->Args ({225, 30})
    ->Args ({300, 30})
    ->Args ({450, 30})
    ->Args ({600, 30})
    ->Args ({450, 10})
    ->Args ({450, 60});

BENCHMARK_MAIN ();

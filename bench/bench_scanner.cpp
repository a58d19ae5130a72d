/*
 * Benchmark of the range-scanner simulator: a 450 x 450 scan of a 60-part scene (6 figurines of 10 parts, the
 * model of Table 2 of Krivic & Solina 2004, on a table).
 */
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>

#include <benchmark/benchmark.h>

#include <cmath>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
sq::ObjectModel
figurine ()
{
  sq::ObjectModel m;
  m.name = "figurine";
  m.units = "mm";
  const auto part = [&] (const char *name, Vector3d a, double e1, double e2) {
    sq::ModelPart p;
    p.name = name;
    p.size = a;
    p.e1 = e1;
    p.e2 = e2;
    m.parts.push_back (p);
  };
  part ("head", Vector3d (8, 8, 10), 0.7, 1.0);
  part ("torso", Vector3d (14, 10, 15), 0.3, 0.9);
  part ("upper_arm_1", Vector3d (5, 5, 13), 0.1, 1.0);
  part ("thigh_1", Vector3d (7, 7, 17), 0.3, 1.0);
  part ("upper_arm_2", Vector3d (5, 5, 13), 0.1, 1.0);
  part ("thigh_2", Vector3d (7, 7, 17), 0.3, 1.0);
  part ("forearm_1", Vector3d (5, 5, 10), 0.1, 1.0);
  part ("forearm_2", Vector3d (5, 5, 10), 0.1, 1.0);
  part ("shank_1", Vector3d (6, 6, 17), 0.3, 1.0);
  part ("shank_2", Vector3d (6, 6, 17), 0.3, 1.0);
  const auto joint = [&] (const char *parent, const char *child, Vector3d rp, Vector3d rc) {
    sq::Joint j;
    j.parent = parent;
    j.child = child;
    j.parent_offset = rp;
    j.child_offset = rc;
    j.type = sq::JointType::FLEXIBLE;
    m.joints.push_back (j);
  };
  joint ("torso", "head", Vector3d (0, 0, 15), Vector3d (0, 0, -10));
  joint ("torso", "upper_arm_1", Vector3d (15, 0, 8), Vector3d (0, 0, 7));
  joint ("torso", "thigh_1", Vector3d (5, 0, -22), Vector3d (0, 0, 7));
  joint ("torso", "upper_arm_2", Vector3d (-15, 0, 8), Vector3d (0, 0, 7));
  joint ("torso", "thigh_2", Vector3d (-5, 0, -22), Vector3d (0, 0, 7));
  joint ("upper_arm_1", "forearm_1", Vector3d (0, 0, -9), Vector3d (0, 0, 10));
  joint ("upper_arm_2", "forearm_2", Vector3d (0, 0, -9), Vector3d (0, 0, 10));
  joint ("thigh_1", "shank_1", Vector3d (0, 0, -14), Vector3d (0, 0, 17));
  joint ("thigh_2", "shank_2", Vector3d (0, 0, -14), Vector3d (0, 0, 17));
  m.central_part = "torso";
  for (const auto &p : m.parts)
    m.search_order.push_back (p.name);
  return m;
}

sq::SceneDescription
benchScene (bool realistic, bool shadows)
{
  sq::SceneDescription scene;
  const sq::ObjectModel model = figurine ();
  for (int i = 0; i < 6; ++i)
  {
    sq::SceneObject obj;
    obj.model_file = "figurine.json";
    obj.model = model;
    const double x = -80.0 + 80.0 * (i % 3), y = (i < 3) ? -50.0 : 50.0;
    obj.pose.linear () = Eigen::AngleAxisd (0.7 * i, Vector3d::UnitZ ()).toRotationMatrix ();
    obj.pose.translation () = Vector3d (x, y, 77.0);
    obj.joint_angles["upper_arm_1"] = Vector3d (0.0, 0.3 + 0.1 * i, 0.0);
    obj.joint_angles["forearm_2"] = Vector3d (0.0, 0.5, 0.0);
    obj.joint_angles["head"] = Vector3d (0.2 * i, 0.1, 0.0);
    scene.objects.push_back (obj);
  }
  scene.planes.push_back (sq::ScenePlane ());
  scene.range_sigma = 0.2;
  if (shadows)
  {
    scene.shadows = true;
    scene.projector_offset = Vector3d (100.0, 0.0, 0.0);
  }
  if (realistic)
  {
    scene.realism = sq::DeformationLevels::realistic ();
    scene.realism_name = "realistic";
  }
  return scene;
}

void
runScan (benchmark::State &state, bool realistic, bool shadows)
{
  sq::RangeScanner scanner;
  std::string error;
  if (!scanner.setScene (benchScene (realistic, shadows), error))
  {
    state.SkipWithError (error.c_str ());
    return;
  }
  sq::ScanResult result;
  for (auto _ : state)
  {
    if (!scanner.scan (result, error))
    {
      state.SkipWithError (error.c_str ());
      return;
    }
    benchmark::DoNotOptimize (result.cloud.points.data ());
  }
  std::size_t parts_hit = 0;
  for (const auto &p : result.parts)
    parts_hit += p.support > 0 ? 1 : 0;
  state.counters["parts"] = static_cast<double> (result.parts.size ());
  state.counters["parts_seen"] = static_cast<double> (parts_hit);
  state.counters["plane_px"] = static_cast<double> (result.plane_pixels);
}

void
BM_Scan450_60Parts_Ideal (benchmark::State &state)
{
  runScan (state, false, false);
}
void
BM_Scan450_60Parts_IdealShadows (benchmark::State &state)
{
  runScan (state, false, true);
}
void
BM_Scan450_60Parts_Realistic (benchmark::State &state)
{
  runScan (state, true, false);
}
void
BM_Scan450_60Parts_RealisticShadows (benchmark::State &state)
{
  runScan (state, true, true);
}
} // namespace

BENCHMARK (BM_Scan450_60Parts_Ideal)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_Scan450_60Parts_IdealShadows)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_Scan450_60Parts_Realistic)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_Scan450_60Parts_RealisticShadows)->Unit (benchmark::kMillisecond)->UseRealTime ();

BENCHMARK_MAIN ();

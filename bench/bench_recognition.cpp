/*
 * Benchmark of part-level recognition (Krivic & Solina 2004): the interpretation-tree search for the 10-part figurine
 * (data/models/figurine.json) among 183 scene parts, the whole recognition with verification, and the search time
 * against the number of scene parts (50, 100, 200, 400).
 *
 * Scenes (deterministic, seed 1): one figurine in an articulated pose with every part's size jittered by up to
 * +-10% (like the simulator's realistic parts), among clutter: random superquadrics of figurine-part scale
 * (semi-axes 4-18 mm, e in [0.1, 1]) — a third of them limb-like cylinders of the figurine's own sizes —
 * scattered over 400 x 400 mm. Verification uses points on the scene superquadrics' surfaces (no range image).
 *
 * The free-space check of the range-image verification (FreeSpaceCheck): setting a 450 x 450 observation (the
 * simulator's image size: a plane 100 mm from the sensor with a 10 mm ball in front, 60 degrees field of view),
 * and judging one model part's 400 surface samples (VerificationOptions::free_space_samples) against it.
 */
#include "test_paths.h"

#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/recognition/free_space_check.h>
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/interpretation_tree_search.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <benchmark/benchmark.h>

#include <random>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
sq::ObjectModel
figurine ()
{
  sq::ObjectModel model;
  std::string error;
  if (!sq::loadObjectModel (sq::test::sourceDir () + "/data/models/figurine.json", model, error))
    throw std::runtime_error (error);
  return model;
}

std::vector<sq::SuperquadricPart>
scene (const sq::ObjectModel &model, int total_parts)
{
  std::mt19937 rng (1);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  const double d2r = M_PI / 180.0;
  const sq::JointAngles angles {{"upper_arm_1", Vector3d (-90, 25, 0) * d2r},
                                {"upper_arm_2", Vector3d (90, 25, 0) * d2r},
                                {"forearm_1", Vector3d (90, 20, 0) * d2r},
                                {"thigh_1", Vector3d (90, 25, 0) * d2r},
                                {"thigh_2", Vector3d (-90, 25, 0) * d2r},
                                {"shank_1", Vector3d (90, -20, 0) * d2r}};
  const Eigen::Isometry3d pose (Eigen::Translation3d (20, -10, 73) * Eigen::AngleAxisd (0.7, Vector3d::UnitZ ()));
  std::vector<sq::SuperquadricPart> parts;
  for (const sq::Superquadric &s : sq::forwardKinematics (model, pose, angles))
  {
    sq::SuperquadricPart p;
    p.model = s;
    p.model.setSize (s.getSize ().cwiseProduct (Vector3d (1 + 0.1 * u (rng), 1 + 0.1 * u (rng), 1 + 0.1 * u (rng))));
    p.label = static_cast<std::uint32_t> (parts.size () + 1);
    parts.push_back (p);
  }
  while (static_cast<int> (parts.size ()) < total_parts)
  {
    sq::SuperquadricPart p;
    Vector3d a;
    double e1, e2;
    if (parts.size () % 3 == 0)
    {
      const sq::ModelPart &limb = model.parts[2 + parts.size () % 8];
      a = limb.size.cwiseProduct (Vector3d (1 + 0.1 * u (rng), 1 + 0.1 * u (rng), 1 + 0.1 * u (rng)));
      e1 = limb.e1;
      e2 = limb.e2;
    }
    else
    {
      a = Vector3d (11 + 7 * u (rng), 11 + 7 * u (rng), 11 + 7 * u (rng));
      e1 = 0.55 + 0.45 * u (rng);
      e2 = 0.55 + 0.45 * u (rng);
    }
    const Vector3d t (200 * u (rng), 200 * u (rng), 20 + 20 * u (rng));
    p.model = sq::Superquadric (a, e1, e2, t, sq::rotationFromEulerZYZ (M_PI * u (rng), M_PI * u (rng), M_PI * u (rng)));
    p.label = static_cast<std::uint32_t> (1000 + parts.size ());
    parts.push_back (p);
  }
  return parts;
}

/** The bare interpretation-tree search: match consistency (V, V', S, H, D), object-size bound, best first, the
  * size threshold P; leaves are not verified (every consistent leaf counts, so the first complete one bounds the
  * rest of the search). */
void
searchOnly (benchmark::State &state)
{
  const sq::ObjectModel model = figurine ();
  const auto parts = scene (model, static_cast<int> (state.range (0)));
  sq::InterpretationTreeSearch search;
  search.setModel (model);
  search.setSceneParts (parts);
  sq::SearchOptions options;
  options.verify = false;
  search.setOptions (options);
  std::uint64_t nodes = 0;
  for (auto _ : state)
  {
    const sq::SearchResult r = search.search ();
    nodes = r.nodes;
    benchmark::DoNotOptimize (r.found);
  }
  state.counters["nodes"] = static_cast<double> (nodes);
}

/** The whole recognition: search, verification with the pose-only refits, arbitration. */
void
recognition (benchmark::State &state)
{
  const sq::ObjectModel model = figurine ();
  const auto parts = scene (model, static_cast<int> (state.range (0)));
  std::size_t found = 0;
  int real = 0;
  for (auto _ : state)
  {
    sq::InterpretationTreeRecognition r;
    r.setObjectModels ({model});
    r.setSceneParts (parts);
    std::vector<sq::RecognitionHypothesis> detections;
    r.recognize (detections);
    found = detections.size ();
    real = detections.empty () ? 0 : detections[0].real_matches;
  }
  state.counters["detections"] = static_cast<double> (found);
  state.counters["real_matches"] = real;
}

/** A 450 x 450 range image from the origin: a plane at z = 100 and a ball of radius 10 at (0, 0, 60). */
Eigen::Matrix3Xd
observation ()
{
  const int side = 450;
  const double half_angle = 0.5236; // 30 degrees
  const Vector3d centre (0, 0, 60);
  Eigen::Matrix3Xd points (3, side * side);
  for (int v = 0; v < side; ++v)
    for (int u = 0; u < side; ++u)
    {
      const Vector3d d = Vector3d (std::tan (-half_angle + 2.0 * half_angle * u / (side - 1)),
                                   std::tan (-half_angle + 2.0 * half_angle * v / (side - 1)), 1.0)
                             .normalized ();
      double t = 100.0 / d.z ();
      const double b = d.dot (centre), disc = b * b - (centre.squaredNorm () - 100.0);
      if (disc >= 0.0)
        t = std::min (t, b - std::sqrt (disc));
      points.col (v * side + u) = t * d;
    }
  return points;
}

/** Setting the observation (the rays' spacing and their lookup). */
void
freeSpaceObservation (benchmark::State &state)
{
  const Eigen::Matrix3Xd points = observation ();
  for (auto _ : state)
  {
    sq::FreeSpaceCheck check;
    std::string error;
    benchmark::DoNotOptimize (check.setObservation (points, Vector3d::Zero (), error));
  }
}

/** One part's 400 surface samples judged against the observation (a ball half in front of the seen one). */
void
freeSpaceEvaluate (benchmark::State &state)
{
  sq::FreeSpaceCheck check;
  std::string error;
  if (!check.setObservation (observation (), Vector3d::Zero (), error))
    throw std::runtime_error (error);
  const sq::Superquadric ball (Vector3d::Constant (10.0), 1.0, 1.0, Vector3d (8, 0, 60), Eigen::Matrix3d::Identity ());
  const std::vector<sq::SurfaceSample> samples = sq::sampleSurfaceUniform (ball, 400, 3);
  std::size_t violating = 0;
  for (auto _ : state)
  {
    const sq::FreeSpaceCounts c = check.evaluate (samples, 2.0);
    violating = c.violating;
    benchmark::DoNotOptimize (violating);
  }
  state.counters["violating"] = static_cast<double> (violating);
}
} // namespace

BENCHMARK (freeSpaceObservation)->Unit (benchmark::kMillisecond);
BENCHMARK (freeSpaceEvaluate)->Unit (benchmark::kMicrosecond);
BENCHMARK (searchOnly)->Arg (183)->Unit (benchmark::kMillisecond);
BENCHMARK (searchOnly)->Arg (50)->Arg (100)->Arg (200)->Arg (400)->Unit (benchmark::kMillisecond);
BENCHMARK (recognition)->Arg (183)->Unit (benchmark::kMillisecond);
BENCHMARK (recognition)->Arg (50)->Arg (100)->Arg (200)->Arg (400)->Unit (benchmark::kMillisecond);

BENCHMARK_MAIN ();

/*
 * Fitting speed (Google Benchmark, one thread). Clouds as in the accuracy tests: 2,000 surface points of
 * a = (1, 0.6, 1.5), e = (0.5, 1.2) in random poses, sigma = 0.01, optional uniform outliers in 1.5x the box.
 * Run: build/bench/bench_fitting --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
 */
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include "synthetic_clouds.h"

#include <benchmark/benchmark.h>

#include <random>

using namespace pcl::superquadric;
using namespace pcl::superquadric::test;

namespace
{
std::vector<Eigen::Matrix3Xd>
clouds (double outliers, bool one_sided)
{
  std::mt19937 rng (42);
  std::vector<Eigen::Matrix3Xd> out;
  for (int k = 0; k < 20; ++k)
  {
    const Superquadric truth (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, Eigen::Vector3d (0.3 * k, -1.0, 2.0),
                              randomRotation (rng));
    Eigen::Matrix3Xd p = one_sided ? oneSidedSurface (truth, 2000, 0.01, randomRotation (rng).col (0), 100 + k)
                                   : noisySurface (truth, 2000, 0.01, 100 + k);
    out.push_back (outliers > 0.0 ? withOutliers (p, outliers, 1.5, 7 + k) : p);
  }
  return out;
}

void
runFits (benchmark::State &state, double outliers, bool one_sided, bool robust)
{
  const std::vector<Eigen::Matrix3Xd> data = clouds (outliers, one_sided);
  FitOptions options;
  options.robust = robust;
  const SuperquadricFitter fitter (options);
  std::size_t k = 0;
  for (auto _ : state)
  {
    FitResult r = fitter.fit (data[k++ % data.size ()]);
    benchmark::DoNotOptimize (r);
  }
  state.SetItemsProcessed (state.iterations ());
}
} // namespace

static void
BM_Fit2000Points (benchmark::State &state)
{
  runFits (state, 0.0, false, false);
}
BENCHMARK (BM_Fit2000Points)->Unit (benchmark::kMillisecond);

static void
BM_Fit2000PointsOneSided (benchmark::State &state)
{
  runFits (state, 0.0, true, false);
}
BENCHMARK (BM_Fit2000PointsOneSided)->Unit (benchmark::kMillisecond);

static void
BM_FitRobust20PercentOutliers (benchmark::State &state)
{
  runFits (state, 0.2, false, true);
}
BENCHMARK (BM_FitRobust20PercentOutliers)->Unit (benchmark::kMillisecond);

static void
BM_FitRobust50PercentOutliers (benchmark::State &state)
{
  runFits (state, 0.5, false, true);
}
BENCHMARK (BM_FitRobust50PercentOutliers)->Unit (benchmark::kMillisecond);

BENCHMARK_MAIN ();

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_segmentation (not installed): the descriptions recoverAndSelect () seeds, grows,
 * selects and merges, and the steps it is made of.
 */
#pragma once

#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl
{
namespace superquadric
{
namespace detail
{
/** The number of OpenMP threads a parallel region may use (1 without OpenMP). */
inline int
maxThreads ()
{
#ifdef _OPENMP
  return std::max (1, omp_get_max_threads ());
#else
  return 1;
#endif
}

/** A description: a region of the image and the model that explains it. */
struct Description
{
  std::shared_ptr<const PartModel> model;
  std::size_t family {0};
  std::vector<int> region;        // sorted grid indices
  std::vector<float> sqr_distance; // per region point
  double rms {0.0};
  bool growing {true};
  bool switch_tried {false};
  std::uint64_t id {0}; // kept while it grows or switches family; a merge makes a new description
};

/** Per-thread scratch: a stamp per grid point marks membership without clearing. */
struct Scratch
{
  std::vector<std::uint32_t> stamp;
  std::uint32_t current {0};

  void
  next (std::size_t size)
  {
    if (stamp.size () != size)
      stamp.assign (size, 0);
    if (++current == 0)
    {
      std::fill (stamp.begin (), stamp.end (), 0);
      current = 1;
    }
  }
};

/** Which selected description explains each point best (smallest distance among those whose region holds it).
  * After the first selection a description grows only into points it explains at least as well as their current
  * best description: it competes for points instead of re-explaining a neighbour's (a box's superquadric creeping
  * over the table plane next to it). */
struct Claims
{
  std::vector<float> best_sqr_distance;
  std::vector<int> owner; // -1: no description holds the point

  void
  compute (const std::vector<Description> &descs, std::size_t grid_size)
  {
    best_sqr_distance.assign (grid_size, std::numeric_limits<float>::infinity ());
    owner.assign (grid_size, -1);
    size.resize (descs.size ());
    parameters.resize (descs.size ());
    for (std::size_t i = 0; i < descs.size (); ++i)
    {
      size[i] = descs[i].region.size ();
      parameters[i] = descs[i].model->parameterCount ();
    }
    for (std::size_t i = 0; i < descs.size (); ++i)
      for (std::size_t k = 0; k < descs[i].region.size (); ++k)
      {
        const int idx = descs[i].region[k];
        if (descs[i].sqr_distance[k] < best_sqr_distance[idx])
        {
          best_sqr_distance[idx] = descs[i].sqr_distance[k];
          owner[idx] = static_cast<int> (i);
        }
      }
  }

  std::vector<std::size_t> size, parameters; // per description

  /** Whether description \a self may take point \a idx at squared distance \a sqr_distance: when it explains the
    * point at least as well as its owner, or when the owner is of a family with fewer parameters and at most twice
    * as large (a face plane of the box that \a self describes: the richer model may cover it; see mergeable()). */
  bool
  allows (int idx, int self, double sqr_distance) const
  {
    if (owner.empty () || owner[idx] < 0 || owner[idx] == self || sqr_distance <= best_sqr_distance[idx])
      return true;
    const auto o = static_cast<std::size_t> (owner[idx]), me = static_cast<std::size_t> (self);
    return !(parameters[o] < parameters[me] && size[o] > 2 * size[me]);
  }
};

/** Merge trials already made and rejected, kept across selection rounds, and the ids of new (merged)
  * descriptions. A pair is tried again only when one of the two has changed family or grown by more than
  * merge_retry_growth since its rejection. */
struct MergeMemory
{
  struct Rejection
  {
    std::size_t size_a, size_b;
    std::size_t family_a, family_b;
  };
  std::map<std::pair<std::uint64_t, std::uint64_t>, Rejection> rejected; // by (smaller id, larger id)
  std::uint64_t next_id {1};

  /** The pair with the smaller id first. */
  static std::pair<const Description *, const Description *>
  ordered (const Description &a, const Description &b)
  {
    return a.id > b.id ? std::make_pair (&b, &a) : std::make_pair (&a, &b);
  }

  bool
  wasRejected (const Description &a, const Description &b, double retry_growth) const
  {
    const auto [lo, hi] = ordered (a, b);
    const auto it = rejected.find (std::make_pair (lo->id, hi->id));
    if (it == rejected.end ())
      return false;
    const Rejection &r = it->second;
    const auto grew = [retry_growth] (std::size_t now, std::size_t then) {
      return static_cast<double> (now) > (1.0 + retry_growth) * static_cast<double> (then);
    };
    return lo->family == r.family_a && hi->family == r.family_b && !grew (lo->region.size (), r.size_a) &&
           !grew (hi->region.size (), r.size_b);
  }

  /** Accepted trials made past the first accepted one, by the pair's models (valid while both are unchanged:
    * a description that grew has a new model; the models are kept alive so that their addresses stay unique). */
  std::map<std::pair<const PartModel *, const PartModel *>, Description> accepted;
  std::vector<std::shared_ptr<const PartModel>> keep_alive;

  void
  keepAccepted (const Description &a, const Description &b, Description &&merged)
  {
    keep_alive.push_back (a.model);
    keep_alive.push_back (b.model);
    accepted[std::make_pair (a.model.get (), b.model.get ())] = std::move (merged);
  }

  bool
  takeAccepted (const Description &a, const Description &b, Description &merged)
  {
    const auto it = accepted.find (std::make_pair (a.model.get (), b.model.get ()));
    if (it == accepted.end ())
      return false;
    merged = std::move (it->second);
    accepted.erase (it);
    return true;
  }

  void
  reject (const Description &a, const Description &b)
  {
    const auto [lo, hi] = ordered (a, b);
    rejected[std::make_pair (lo->id, hi->id)] =
        Rejection {lo->region.size (), hi->region.size (), lo->family, hi->family};
  }
};

// description_fitting.cpp: fitting a family to points of the range image, and what a description is worth.
Eigen::Matrix3Xd
gather (const OrganizedPoints &grid, const std::vector<int> &indices, int limit);

double
descriptionValue (const std::vector<float> &sqr_distance, std::size_t parameters, double tau,
                  const RecoverAndSelectParameters &p);

double
upperValue (std::size_t count, const PartModelFamily &family, const RecoverAndSelectParameters &p);

double
rmsOf (const std::vector<float> &sqr_distance);

Description
refit (const OrganizedPoints &grid, const PartModelFamily &family, std::size_t f, const PartModel *warm,
       const std::vector<int> &candidates, double tau, const RecoverAndSelectParameters &p, double &value);

// seeding.cpp
std::vector<Description>
placeSeeds (const OrganizedPoints &grid, const PartModelFamily &family, int window, int spacing, int offset,
            const std::vector<std::uint8_t> *blocked);

void
refitWeakSeeds (std::vector<Description> &descs, const OrganizedPoints &grid,
                const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
                double max_step, const RecoverAndSelectParameters &p);

// region_growth.cpp
void
growDescription (Description &desc, const OrganizedPoints &grid,
                 const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
                 double max_step, int depth, bool may_switch, const RecoverAndSelectParameters &p, Scratch &scratch,
                 const Claims *claims, int self);

// description_selection.cpp
std::vector<std::size_t>
selectDescriptions (const std::vector<Description> &descs, std::size_t grid_size, double tau,
                    const RecoverAndSelectParameters &p);

void
dropRedundant (std::vector<Description> &descs, std::size_t grid_size, const RecoverAndSelectParameters &p);

// description_merging.cpp
int
mergeAdjacent (std::vector<Description> &descs, const OrganizedPoints &grid,
               const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
               const RecoverAndSelectParameters &p, MergeMemory &memory);

// noise_estimation.cpp
std::vector<double>
windowNoise (const OrganizedPoints &grid, int radius, int step, double max_step);

double
neighbourSpacing (const OrganizedPoints &grid);

double
seedResidual (const std::vector<Description> &seeds);

} // namespace detail
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <unordered_map>
#include <unordered_set>

namespace pcl
{
namespace superquadric
{
namespace
{
/** O >= T P, with a tiny relative slack so that exact boundaries (O == T P in real numbers) are not lost to
  * rounding of T P. */
bool
atLeast (std::size_t overlap, double tolerance, std::size_t size)
{
  const double p = static_cast<double> (size);
  return static_cast<double> (overlap) >= tolerance * p - 1e-9 * p;
}

struct Region
{
  std::uint32_t label = 0;
  std::size_t size = 0;
  bool classified = false;
  /** Overlapping regions of the other segmentation: (index, pixels), by increasing index. */
  std::vector<std::pair<std::size_t, std::size_t>> overlaps;
};

void
classify (HooverRegion &out, HooverClass c, std::vector<std::uint32_t> matched)
{
  std::sort (matched.begin (), matched.end ());
  out.classification = c;
  out.matched = std::move (matched);
}
} // namespace

const char *
toString (HooverClass c)
{
  switch (c)
  {
  case HooverClass::CORRECT: return "correct";
  case HooverClass::OVER_SEGMENTED: return "over";
  case HooverClass::UNDER_SEGMENTED: return "under";
  case HooverClass::MISSED: return "missed";
  case HooverClass::NOISE: return "noise";
  }
  return "unknown";
}

std::string
HooverResult::summary () const
{
  char buf[256];
  std::snprintf (buf, sizeof (buf), "hoover T=%.2f: gt %zu, machine %zu, correct %zu, over %zu, under %zu, "
                 "missed %zu, noise %zu", tolerance, gt_regions, machine_regions, correct, over, under, missed,
                 noise);
  return buf;
}

bool
evaluateSegmentation (const std::vector<std::uint32_t> &gt_labels, const std::vector<std::uint32_t> &machine_labels,
                      const HooverOptions &options, HooverResult &result, std::string &error)
{
  result = HooverResult ();
  const double T = options.tolerance;
  if (!(T > 0.5 && T <= 1.0))
  {
    error = "the tolerance T must be in (0.5, 1], got " + std::to_string (T);
    return false;
  }
  if (gt_labels.size () != machine_labels.size ())
  {
    error = "the label images differ in size: " + std::to_string (gt_labels.size ()) + " ground-truth vs " +
            std::to_string (machine_labels.size ()) + " machine labels";
    return false;
  }
  result.tolerance = T;
  const std::unordered_set<std::uint32_t> ignore (options.ignore_labels.begin (), options.ignore_labels.end ());
  const std::size_t n_pixels = gt_labels.size ();

  // Ground-truth region per pixel (after the label map), and the region sizes.
  std::vector<char> keep (n_pixels, 0);
  std::vector<std::uint32_t> gt_mapped (n_pixels, 0);
  std::map<std::uint32_t, std::size_t> gt_size;
  for (std::size_t i = 0; i < n_pixels; ++i)
  {
    if (ignore.count (gt_labels[i]))
      continue;
    keep[i] = 1;
    gt_mapped[i] = options.gt_label_map ? options.gt_label_map (gt_labels[i]) : gt_labels[i];
    ++gt_size[gt_mapped[i]];
  }
  std::vector<Region> gt;
  std::unordered_map<std::uint32_t, std::size_t> gt_index;
  for (const auto &[label, size] : gt_size)
    if (size >= options.min_region_size)
    {
      gt_index[label] = gt.size ();
      Region r;
      r.label = label;
      r.size = size;
      gt.push_back (std::move (r));
    }
    else
      ++result.small_gt_regions;

  // Machine regions and the overlap table, over the counted pixels only.
  std::map<std::uint32_t, std::size_t> machine_size;
  std::map<std::pair<std::size_t, std::uint32_t>, std::size_t> overlap; // (gt index, machine label) -> pixels
  std::vector<std::size_t> pixel_gt (n_pixels, 0);
  for (std::size_t i = 0; i < n_pixels; ++i)
  {
    if (!keep[i])
    {
      ++result.ignored_pixels;
      continue;
    }
    const auto it = gt_index.find (gt_mapped[i]);
    if (it == gt_index.end ())
    {
      ++result.ignored_pixels;
      continue;
    }
    ++result.pixels;
    if (machine_labels[i] == 0)
    {
      ++result.unassigned_pixels;
      continue;
    }
    ++machine_size[machine_labels[i]];
    ++overlap[{it->second, machine_labels[i]}];
  }
  std::vector<Region> machine;
  std::unordered_map<std::uint32_t, std::size_t> machine_index;
  for (const auto &[label, size] : machine_size)
  {
    machine_index[label] = machine.size ();
    Region r;
    r.label = label;
    r.size = size;
    machine.push_back (std::move (r));
  }
  for (const auto &[key, pixels] : overlap)
  {
    const std::size_t n = key.first, m = machine_index.at (key.second);
    gt[n].overlaps.emplace_back (m, pixels);
    machine[m].overlaps.emplace_back (n, pixels);
  }
  for (Region &r : machine)
    std::sort (r.overlaps.begin (), r.overlaps.end ());

  result.gt_regions = gt.size ();
  result.machine_regions = machine.size ();
  result.gt.resize (gt.size ());
  result.machine.resize (machine.size ());
  for (std::size_t n = 0; n < gt.size (); ++n)
  {
    result.gt[n].label = gt[n].label;
    result.gt[n].size = gt[n].size;
    result.gt[n].classification = HooverClass::MISSED;
  }
  for (std::size_t m = 0; m < machine.size (); ++m)
  {
    result.machine[m].label = machine[m].label;
    result.machine[m].size = machine[m].size;
    result.machine[m].classification = HooverClass::NOISE;
  }

  // 1. Correct detections.
  for (std::size_t n = 0; n < gt.size (); ++n)
    for (const auto &[m, o] : gt[n].overlaps)
      if (!gt[n].classified && !machine[m].classified && atLeast (o, T, gt[n].size) &&
          atLeast (o, T, machine[m].size))
      {
        gt[n].classified = machine[m].classified = true;
        classify (result.gt[n], HooverClass::CORRECT, {machine[m].label});
        classify (result.machine[m], HooverClass::CORRECT, {gt[n].label});
        ++result.correct;
      }

  // 2. Over-segmentations: one ground-truth region, several machine regions mostly inside it.
  for (std::size_t n = 0; n < gt.size (); ++n)
  {
    if (gt[n].classified)
      continue;
    std::vector<std::size_t> parts;
    std::size_t sum = 0;
    for (const auto &[m, o] : gt[n].overlaps)
      if (!machine[m].classified && atLeast (o, T, machine[m].size))
      {
        parts.push_back (m);
        sum += o;
      }
    if (parts.size () < 2 || !atLeast (sum, T, gt[n].size))
      continue;
    std::vector<std::uint32_t> labels;
    for (std::size_t m : parts)
    {
      machine[m].classified = true;
      classify (result.machine[m], HooverClass::OVER_SEGMENTED, {gt[n].label});
      labels.push_back (machine[m].label);
    }
    gt[n].classified = true;
    classify (result.gt[n], HooverClass::OVER_SEGMENTED, labels);
    ++result.over;
  }

  // 3. Under-segmentations: one machine region, several ground-truth regions mostly inside it.
  for (std::size_t m = 0; m < machine.size (); ++m)
  {
    if (machine[m].classified)
      continue;
    std::vector<std::size_t> parts;
    std::size_t sum = 0;
    for (const auto &[n, o] : machine[m].overlaps)
      if (!gt[n].classified && atLeast (o, T, gt[n].size))
      {
        parts.push_back (n);
        sum += o;
      }
    if (parts.size () < 2 || !atLeast (sum, T, machine[m].size))
      continue;
    std::vector<std::uint32_t> labels;
    for (std::size_t n : parts)
    {
      gt[n].classified = true;
      classify (result.gt[n], HooverClass::UNDER_SEGMENTED, {machine[m].label});
      labels.push_back (gt[n].label);
    }
    machine[m].classified = true;
    classify (result.machine[m], HooverClass::UNDER_SEGMENTED, labels);
    ++result.under;
  }

  // 4. Whatever is left.
  for (const Region &r : gt)
    result.missed += r.classified ? 0 : 1;
  for (const Region &r : machine)
    result.noise += r.classified ? 0 : 1;
  result.correct_fraction = gt.empty () ? 0.0 : static_cast<double> (result.correct) / gt.size ();
  return true;
}

bool
extractLabels (const pcl::PCLPointCloud2 &cloud, std::vector<std::uint32_t> &labels, std::string &error,
               const std::string &field)
{
  labels.clear ();
  const pcl::PCLPointField *f = nullptr;
  for (const auto &candidate : cloud.fields)
    if (candidate.name == field)
      f = &candidate;
  if (!f)
  {
    error = "no '" + field + "' field";
    return false;
  }
  static const std::size_t kSize[] = {0, 1, 1, 2, 2, 4, 4, 4, 8, 8, 8};
  if (f->datatype < 1 || f->datatype > 10 || f->count != 1)
  {
    error = "the '" + field + "' field is not a single number";
    return false;
  }
  const std::size_t bytes = kSize[f->datatype];
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  if (f->offset + bytes > cloud.point_step || n * cloud.point_step > cloud.data.size ())
  {
    error = "the point data is truncated or inconsistent with the fields";
    return false;
  }
  labels.resize (n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint8_t *p = cloud.data.data () + i * cloud.point_step + f->offset;
    double value = 0.0;
    switch (f->datatype)
    {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy (&v, p, 1); value = v; break; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy (&v, p, 1); value = v; break; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy (&v, p, 2); value = v; break; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy (&v, p, 2); value = v; break; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy (&v, p, 4); value = v; break; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy (&v, p, 4); labels[i] = v; continue; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy (&v, p, 4); value = v; break; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy (&v, p, 8); value = v; break; }
    case pcl::PCLPointField::INT64: { std::int64_t v; std::memcpy (&v, p, 8); value = static_cast<double> (v); break; }
    case pcl::PCLPointField::UINT64: { std::uint64_t v; std::memcpy (&v, p, 8); value = static_cast<double> (v); break; }
    default: break;
    }
    if (!(value >= 0.0 && value <= 4294967295.0) || std::floor (value) != value)
    {
      error = "the '" + field + "' field holds " + std::to_string (value) + " at point " + std::to_string (i) +
              ", not a label (a non-negative 32-bit integer)";
      labels.clear ();
      return false;
    }
    labels[i] = static_cast<std::uint32_t> (value);
  }
  return true;
}

bool
evaluateSegmentation (const pcl::PCLPointCloud2 &gt, const pcl::PCLPointCloud2 &machine,
                      const HooverOptions &options, HooverResult &result, std::string &error)
{
  if (gt.width != machine.width || gt.height != machine.height)
  {
    error = "the clouds differ in size: ground truth " + std::to_string (gt.width) + " x " +
            std::to_string (gt.height) + ", segmentation " + std::to_string (machine.width) + " x " +
            std::to_string (machine.height);
    return false;
  }
  std::vector<std::uint32_t> a, b;
  std::string why;
  if (!extractLabels (gt, a, why))
  {
    error = "ground truth: " + why;
    return false;
  }
  if (!extractLabels (machine, b, why))
  {
    error = "segmentation: " + why;
    return false;
  }
  return evaluateSegmentation (a, b, options, result, error);
}

} // namespace superquadric
} // namespace pcl

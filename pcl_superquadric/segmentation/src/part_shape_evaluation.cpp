/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/part_shape_evaluation.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace pcl
{
namespace superquadric
{
std::vector<PartShapeComparison>
comparePartShapes (const HooverResult &result, const std::vector<SuperquadricPart> &gt_parts,
                   const std::vector<SuperquadricPart> &machine_parts)
{
  std::map<std::uint32_t, const SuperquadricPart *> gt, machine;
  for (const SuperquadricPart &p : gt_parts)
    if (p.type == PartModelType::SUPERQUADRIC && p.model.isValid ())
      gt.emplace (p.label, &p);
  for (const SuperquadricPart &p : machine_parts)
    if (p.type == PartModelType::SUPERQUADRIC && p.model.isValid ())
      machine.emplace (p.label, &p);
  std::vector<PartShapeComparison> out;
  for (const HooverRegion &r : result.gt)
  {
    if (r.classification != HooverClass::CORRECT || r.matched.size () != 1)
      continue;
    const auto g = gt.find (r.label);
    const auto m = machine.find (r.matched.front ());
    if (g == gt.end () || m == machine.end ())
      continue;
    PartShapeComparison c;
    c.gt_label = r.label;
    c.machine_label = r.matched.front ();
    c.volume_ratio = m->second->model.volume () / g->second->model.volume ();
    Eigen::Vector3d a = m->second->model.getSize (), b = g->second->model.getSize ();
    std::sort (a.data (), a.data () + 3);
    std::sort (b.data (), b.data () + 3);
    c.size_ratio = a.cwiseQuotient (b);
    if (std::isfinite (c.volume_ratio) && c.size_ratio.allFinite ())
      out.push_back (c);
  }
  return out;
}

double
quantile (std::vector<double> values, double q)
{
  if (values.empty ())
    return 0.0;
  std::sort (values.begin (), values.end ());
  const double clamped = std::clamp (q, 0.0, 1.0);
  const auto rank = static_cast<std::size_t> (std::ceil (clamped * static_cast<double> (values.size ())));
  return values[rank == 0 ? 0 : rank - 1];
}

} // namespace superquadric
} // namespace pcl

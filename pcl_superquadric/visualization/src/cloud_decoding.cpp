/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Field decoding of SceneRenderer: the points and colours of a PCLPointCloud2 (x y z, label or rgb / rgba),
 * read field by field.
 */
#include <pcl/superquadric/visualization/scene_renderer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace
{
/** Size in bytes of a PCLPointField datatype, 0 when unknown. */
std::size_t
fieldSize (std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
  case pcl::PCLPointField::UINT8:
    return 1;
  case pcl::PCLPointField::INT16:
  case pcl::PCLPointField::UINT16:
    return 2;
  case pcl::PCLPointField::INT32:
  case pcl::PCLPointField::UINT32:
  case pcl::PCLPointField::FLOAT32:
    return 4;
  case pcl::PCLPointField::FLOAT64:
    return 8;
  default:
    return 0;
  }
}

template <typename T>
T
loadUnaligned (const std::uint8_t *p)
{
  T value;
  std::memcpy (&value, p, sizeof (T));
  return value;
}

/** Value of a scalar field as a double. */
double
readScalar (const std::uint8_t *p, std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
    return loadUnaligned<std::int8_t> (p);
  case pcl::PCLPointField::UINT8:
    return loadUnaligned<std::uint8_t> (p);
  case pcl::PCLPointField::INT16:
    return loadUnaligned<std::int16_t> (p);
  case pcl::PCLPointField::UINT16:
    return loadUnaligned<std::uint16_t> (p);
  case pcl::PCLPointField::INT32:
    return loadUnaligned<std::int32_t> (p);
  case pcl::PCLPointField::UINT32:
    return loadUnaligned<std::uint32_t> (p);
  case pcl::PCLPointField::FLOAT32:
    return loadUnaligned<float> (p);
  case pcl::PCLPointField::FLOAT64:
    return loadUnaligned<double> (p);
  default:
    return std::numeric_limits<double>::quiet_NaN ();
  }
}

const pcl::PCLPointField *
findField (const pcl::PCLPointCloud2 &cloud, const std::string &name)
{
  for (const pcl::PCLPointField &field : cloud.fields)
    if (field.name == name)
      return &field;
  return nullptr;
}

/** Label of a label-field value: integral, non-negative, else 0 (unlabelled). */
std::uint32_t
toLabel (double value)
{
  if (!std::isfinite (value) || value < 0.0 || value > 4294967295.0)
    return 0;
  return static_cast<std::uint32_t> (value);
}

void
setError (std::string *error, const std::string &message)
{
  if (error)
    *error = message;
}
} // namespace

bool
SceneRenderer::addCloud (const pcl::PCLPointCloud2 &cloud, std::string *error)
{
  const pcl::PCLPointField *fx = findField (cloud, "x");
  const pcl::PCLPointField *fy = findField (cloud, "y");
  const pcl::PCLPointField *fz = findField (cloud, "z");
  if (!fx || !fy || !fz)
  {
    setError (error, "the cloud has no x, y and z fields");
    return false;
  }
  const std::size_t width = cloud.width;
  const std::size_t height = cloud.height;
  const std::size_t point_step = cloud.point_step;
  const std::size_t row_step = cloud.row_step != 0 ? cloud.row_step : width * point_step;
  if (width * height == 0)
    return true;
  if (point_step == 0 || row_step < width * point_step || cloud.data.size () < row_step * height)
  {
    setError (error, "the cloud's data size does not match its header (width, height, point_step)");
    return false;
  }
  const auto fits = [point_step] (const pcl::PCLPointField *f) {
    const std::size_t size = fieldSize (f->datatype);
    return size != 0 && f->offset + size <= point_step;
  };
  for (const pcl::PCLPointField *f : {fx, fy, fz})
    if (!fits (f) || (f->datatype != pcl::PCLPointField::FLOAT32 && f->datatype != pcl::PCLPointField::FLOAT64))
    {
      setError (error, "field '" + f->name + "' must be a FLOAT32 or FLOAT64 scalar inside the point");
      return false;
    }

  const pcl::PCLPointField *flabel = findField (cloud, "label");
  if (flabel && !fits (flabel))
    flabel = nullptr;
  const pcl::PCLPointField *frgb = findField (cloud, "rgb");
  if (!frgb)
    frgb = findField (cloud, "rgba");
  if (frgb && (fieldSize (frgb->datatype) != 4 || !fits (frgb)))
    frgb = nullptr;

  enum class Mode { LABEL, RGB, DEPTH, SINGLE } mode = Mode::DEPTH;
  switch (options_.point_coloring)
  {
  case PointColoring::AUTO:
    mode = flabel ? Mode::LABEL : (frgb ? Mode::RGB : Mode::DEPTH);
    break;
  case PointColoring::DEPTH:
    mode = Mode::DEPTH;
    break;
  case PointColoring::SINGLE:
    mode = Mode::SINGLE;
    break;
  }

  const std::size_t first = points_.size ();
  std::vector<double> depth;
  for (std::size_t row = 0; row < height; ++row)
    for (std::size_t col = 0; col < width; ++col)
    {
      const std::uint8_t *p = cloud.data.data () + row * row_step + col * point_step;
      const Eigen::Vector3d xyz (readScalar (p + fx->offset, fx->datatype), readScalar (p + fy->offset, fy->datatype),
                                 readScalar (p + fz->offset, fz->datatype));
      if (!xyz.allFinite ())
        continue;
      points_.push_back (xyz.cast<float> ());
      Color8 c {0, 0, 0};
      switch (mode)
      {
      case Mode::LABEL:
        c = labelColor (toLabel (readScalar (p + flabel->offset, flabel->datatype)));
        break;
      case Mode::RGB: {
        const std::uint32_t v = loadUnaligned<std::uint32_t> (p + frgb->offset);
        c = {static_cast<std::uint8_t> ((v >> 16) & 0xff), static_cast<std::uint8_t> ((v >> 8) & 0xff),
             static_cast<std::uint8_t> (v & 0xff)};
        break;
      }
      case Mode::DEPTH:
        depth.push_back ((xyz - options_.sensor_origin).norm ());
        break;
      case Mode::SINGLE:
        for (int k = 0; k < 3; ++k)
          c[k] = static_cast<std::uint8_t> (std::lround (std::clamp (options_.point_color[k], 0.0, 1.0) * 255.0));
        break;
      }
      colors_.push_back (c);
    }
  if (mode == Mode::DEPTH && !depth.empty ())
  {
    const auto [lo, hi] = std::minmax_element (depth.begin (), depth.end ());
    const double range = *hi - *lo;
    for (std::size_t i = 0; i < depth.size (); ++i)
      colors_[first + i] = depthColor (range > 0.0 ? (depth[i] - *lo) / range : 0.5);
  }
  return true;
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl

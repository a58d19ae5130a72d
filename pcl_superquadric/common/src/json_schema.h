/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_common and pcl_superquadric_simulation (not installed, included by no public header):
 * the JSON schema checks of the object-model and scene parsers. Every check throws SchemaError with a message
 * "path: reason" naming the offending key, e.g. "parts[2].a[0]: must be positive, got -1"; a path is built with
 * keyPath () and indexPath (), "" being the top level.
 */
#pragma once

#include <pcl/superquadric/common/input_limits.h>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <sstream>
#include <string>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace json_schema
{
/** \brief A validation failure; the parsers catch it and return its message. */
struct SchemaError
{
  std::string message;
};

[[noreturn]] inline void
fail (const std::string &path, const std::string &reason)
{
  throw SchemaError {path + ": " + reason};
}

/** \brief The path of key \a key of the object at \a path. */
inline std::string
keyPath (const std::string &path, const std::string &key)
{
  return path.empty () ? key : path + "." + key;
}

/** \brief The path of element \a i of the array at \a path. */
inline std::string
indexPath (const std::string &path, std::size_t i)
{
  return path + "[" + std::to_string (i) + "]";
}

/** \brief A number as a message shows it (6 significant digits). */
inline std::string
formatNumber (double v)
{
  std::ostringstream ss;
  ss << v;
  return ss.str ();
}

inline std::string
typeName (const nlohmann::json &j)
{
  return j.type_name ();
}

inline const nlohmann::json &
requireObject (const nlohmann::json &j, const std::string &path)
{
  if (!j.is_object ())
  {
    if (path.empty ())
      fail ("(top level)", "expected a JSON object, got " + typeName (j));
    fail (path, "expected an object, got " + typeName (j));
  }
  return j;
}

/** \brief \a object must be an object with no keys but \a allowed (to catch typos). */
inline void
checkKeys (const nlohmann::json &object, const std::string &path, const std::set<std::string> &allowed)
{
  requireObject (object, path);
  for (auto it = object.begin (); it != object.end (); ++it)
    if (allowed.count (it.key ()) == 0)
    {
      std::string list;
      for (const auto &k : allowed)
        list += (list.empty () ? "" : ", ") + k;
      fail (keyPath (path, it.key ()), "unknown key (allowed: " + list + ")");
    }
}

/** \brief Key \a key of \a object (at \a path); \a what, when given, says what is missing. */
inline const nlohmann::json &
requireKey (const nlohmann::json &object, const std::string &path, const std::string &key,
            const std::string &what = "")
{
  const auto it = object.find (key);
  if (it == object.end ())
    fail (keyPath (path, key), "missing required key" + (what.empty () ? std::string () : " (" + what + ")"));
  return *it;
}

/** \brief Key \a key of \a object, or null when absent. */
inline const nlohmann::json *
optionalKey (const nlohmann::json &object, const std::string &key)
{
  const auto it = object.find (key);
  return it == object.end () ? nullptr : &*it;
}

inline const nlohmann::json &
requireArray (const nlohmann::json &j, const std::string &path)
{
  if (!j.is_array ())
    fail (path, "expected an array, got " + typeName (j));
  return j;
}

inline const nlohmann::json &
requireArray (const nlohmann::json &j, const std::string &path, std::size_t size)
{
  if (!j.is_array ())
    fail (path, "expected an array of " + std::to_string (size) + " elements, got " + typeName (j));
  if (j.size () != size)
    fail (path, "expected " + std::to_string (size) + " elements, got " + std::to_string (j.size ()));
  return j;
}

inline std::string
getString (const nlohmann::json &j, const std::string &path, bool allow_empty = false)
{
  if (!j.is_string ())
    fail (path, "expected a string, got " + typeName (j));
  std::string s = j.get<std::string> ();
  if (!allow_empty && s.empty ())
    fail (path, "must not be empty");
  return s;
}

inline bool
getBoolean (const nlohmann::json &j, const std::string &path)
{
  if (!j.is_boolean ())
    fail (path, "expected true or false, got " + typeName (j));
  return j.get<bool> ();
}

/** \brief A finite number within +-kMaxInputMagnitude (isPlausibleInput ()). */
inline double
getNumber (const nlohmann::json &j, const std::string &path)
{
  if (!j.is_number ())
    fail (path, "expected a number, got " + typeName (j));
  const double v = j.get<double> ();
  if (!std::isfinite (v))
    fail (path, "must be a finite number");
  if (!isPlausibleInput (v))
    fail (path, "must be within +-1e15, got " + formatNumber (v));
  return v;
}

/** \brief What a message says was found instead of a valid integer: the number itself, or the JSON type. */
inline std::string
nonIntegerName (const nlohmann::json &j)
{
  return j.is_number () ? formatNumber (j.get<double> ()) : typeName (j);
}

/** \brief An integer in the range of int. */
inline long long
getInteger (const nlohmann::json &j, const std::string &path)
{
  if (j.is_number_unsigned ())
  {
    const auto u = j.get<std::uint64_t> ();
    if (u > static_cast<std::uint64_t> (std::numeric_limits<int>::max ()))
      fail (path, "integer out of range");
    return static_cast<long long> (u);
  }
  if (!j.is_number_integer ())
    fail (path, "expected an integer, got " + nonIntegerName (j));
  const auto v = j.get<std::int64_t> ();
  if (v < std::numeric_limits<int>::min () || v > std::numeric_limits<int>::max ())
    fail (path, "integer out of range");
  return v;
}

/** \brief An integer in [\a min, \a max] (\a min <= \a max, 0 <= \a max). */
inline int
getInteger (const nlohmann::json &j, const std::string &path, int min, int max)
{
  long long v = 0;
  bool ok = false;
  if (j.is_number_unsigned ())
  {
    const auto u = j.get<std::uint64_t> ();
    ok = u <= static_cast<std::uint64_t> (max);
    v = ok ? static_cast<long long> (u) : 0;
  }
  else if (j.is_number_integer ())
  {
    v = j.get<std::int64_t> ();
    ok = true;
  }
  if (!ok || v < min || v > max)
    fail (path, "must be an integer in [" + std::to_string (min) + ", " + std::to_string (max) + "], got " +
                    nonIntegerName (j));
  return static_cast<int> (v);
}

/** \brief An array of 3 numbers (getNumber ()). */
inline Eigen::Vector3d
getVector3 (const nlohmann::json &j, const std::string &path)
{
  requireArray (j, path, 3);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = getNumber (j[i], indexPath (path, i));
  return v;
}

/** \brief An array of 3 positive numbers. */
inline Eigen::Vector3d
getPositiveVector3 (const nlohmann::json &j, const std::string &path)
{
  const Eigen::Vector3d v = getVector3 (j, path);
  for (int i = 0; i < 3; ++i)
    if (!(v[i] > 0.0))
      fail (indexPath (path, i), "must be positive, got " + formatNumber (v[i]));
  return v;
}

/** \brief Optional number key: \a out is left unchanged when \a key is absent. */
inline void
optionalNumber (const nlohmann::json &object, const std::string &path, const std::string &key, double &out)
{
  if (const nlohmann::json *j = optionalKey (object, key))
    out = getNumber (*j, keyPath (path, key));
}

/** \brief Optional 3-vector key: \a out is left unchanged when \a key is absent. */
inline void
optionalVector3 (const nlohmann::json &object, const std::string &path, const std::string &key, Eigen::Vector3d &out)
{
  if (const nlohmann::json *j = optionalKey (object, key))
    out = getVector3 (*j, keyPath (path, key));
}
} // namespace json_schema
} // namespace detail
} // namespace superquadric
} // namespace pcl

/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
/*
 * Part-level object model files (JSON), see also docs/formats/object_model_format.md.
 *
 *   {
 *     "format": "pcl_superquadric.object_model",      required, exactly this string
 *     "version": 1,                                    required, integer 1
 *     "name": "figurine",                              required, non-empty string
 *     "units": "mm",                                   required, "mm", "cm" or "m" (all lengths in the file)
 *     "description": "...",                            optional string (not kept in memory)
 *     "parts": [                                       required, non-empty array, unique names
 *       {"name": "head", "a": [8, 8, 10], "e": [0.7, 1.0],
 *        "paper_index": 0}                             paper_index: optional, unique integer >= 0 (only
 *     ],                                               documentation; not kept in memory)
 *     "central_part": "torso",                         required, a part; never a joint's child
 *     "joints": [                                      optional (default []); the parts must form a tree rooted
 *       {"parent": "torso", "child": "head",           at the central part: every other part is the child of
 *        "r_parent": [0, 0, 15],                       exactly one joint. r_parent = r_ij (parent frame),
 *        "r_child": [0, 0, -10],                       r_child = r_ji (child frame)
 *        "type": "flexible",                           "flexible" or "rigid"
 *        "limits_zyz_deg": [[-180,180],[0,60],[-180,180]]},   flexible only, optional
 *       {"parent": "A", "child": "B", "r_parent": [...], "r_child": [...],
 *        "type": "rigid", "rotation_zyz_deg": [0, 10, 0]}     rigid only, optional (default [0,0,0])
 *     ],
 *     "search_order": ["head", "torso", ...],          required, a permutation of the part names
 *     "constraints": {                                 optional; keys are part names; per part all optional:
 *       "head":  {"volume": [1000, 6000],              interval (>= 0)
 *                 "size": [[6.5,15],[5,11],[3,9]],     3 intervals (>= 0) or null (a'_1, a'_2, a'_3)
 *                 "shape": [[0.5,1.4],[0.4,1.5]]},     2 intervals (>= 0) or null (e'_1, e'_2)
 *       "torso": {"volume": [3500, 14000],
 *                 "extended_volume": {"range": [5500, 20000], "distance": 12},   V'_i and S_i (> 0)
 *                 "distance": [{"to": "head", "range": [16, 27]}]}   D_ij; "to" must come earlier in
 *     },                                                               search_order, at most once per part
 *     "verification": {                                optional; all keys optional
 *       "min_real_matches": 5,                         P, integer in [1, number of parts] (default 1)
 *       "min_connected_matches": 4,                    P_c, integer in [0, P] (default 0 = not checked)
 *       "max_fit_error": 2.5,                          E > 0 (default 2.5)
 *       "max_pole_displacement": {"torso": 3},         D_i >= 0 per part name (unreliable parts)
 *       "max_rigid_angle_deg": 20,                     in [0, 180] (default 20.05 = 0.35 rad)
 *       "score_margin": 0.5,                           in [0, 1] (default 1 = no score threshold)
 *       "open_joint_samples": 3,                       integer in [0, 1000] (default 0 = open joints not checked)
 *       "up_axis": [0, 0, 1],                          non-zero, the central part's frame (normalised; default none)
 *       "max_up_angle_deg": 30}                        in [0, 180], only with up_axis (default 180)
 *   }
 *
 * An interval is [min, max] with finite numbers and min <= max. Angles are degrees in the file (keys ending
 * in _deg) and radians in memory. Unknown keys are rejected at every level (to catch typos). Errors name the
 * key path and the reason, e.g. "joints[2].child: unknown part 'hand'".
 */
#include "json_schema.h"

#include <pcl/superquadric/common/object_model.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pcl
{
namespace superquadric
{
namespace
{
using nlohmann::json;
using namespace detail::json_schema;

constexpr const char *kFormat = "pcl_superquadric.object_model";
constexpr int kVersion = 1;
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kRadToDeg = 180.0 / M_PI;

/** [min, max]; \a non_negative rejects a negative min. */
Interval
getInterval (const json &j, const std::string &path, bool non_negative)
{
  if (!j.is_array () || j.size () != 2)
    fail (path, "expected an interval [min, max], got " +
                    (j.is_array () ? "an array of " + std::to_string (j.size ()) + " elements" : typeName (j)));
  Interval interval;
  interval.min = getNumber (j[0], path + "[0]");
  interval.max = getNumber (j[1], path + "[1]");
  if (interval.min > interval.max)
    fail (path, "min > max");
  if (non_negative && interval.min < 0.0)
    fail (path + "[0]", "must not be negative");
  return interval;
}

std::string
quoteName (const std::string &s)
{
  return "'" + s + "'";
}

/** Part lookup that reports unknown names. */
struct PartNames
{
  std::map<std::string, int> index;

  void
  require (const std::string &name, const std::string &path) const
  {
    if (index.count (name) == 0)
      fail (path, "unknown part " + quoteName (name));
  }
};

void
parseParts (const json &root, ObjectModel &model, PartNames &names)
{
  const json &parts = requireKey (root, "", "parts");
  requireArray (parts, "parts");
  if (parts.empty ())
    fail ("parts", "must contain at least one part");
  std::set<long long> paper_indices;
  for (std::size_t i = 0; i < parts.size (); ++i)
  {
    const std::string path = "parts[" + std::to_string (i) + "]";
    const json &p = requireObject (parts[i], path);
    checkKeys (p, path, {"name", "a", "e", "paper_index"});
    ModelPart part;
    part.name = getString (requireKey (p, path, "name"), path + ".name");
    if (names.index.count (part.name) != 0)
      fail (path + ".name", "duplicate part name " + quoteName (part.name));
    part.size = getPositiveVector3 (requireKey (p, path, "a"), path + ".a");
    const json &e = requireArray (requireKey (p, path, "e"), path + ".e", 2);
    const double eps[2] = {getNumber (e[0], path + ".e[0]"), getNumber (e[1], path + ".e[1]")};
    for (int k = 0; k < 2; ++k)
      if (!(eps[k] > 0.0 && eps[k] <= 2.0))
        fail (path + ".e[" + std::to_string (k) + "]", "shape exponent must be in (0, 2]");
    part.e1 = eps[0];
    part.e2 = eps[1];
    if (const json *pi = optionalKey (p, "paper_index"))
    {
      const long long v = getInteger (*pi, path + ".paper_index");
      if (v < 0)
        fail (path + ".paper_index", "must not be negative");
      if (!paper_indices.insert (v).second)
        fail (path + ".paper_index", "duplicate paper_index " + std::to_string (v));
    }
    names.index[part.name] = static_cast<int> (i);
    model.parts.push_back (part);
  }
}

void
parseJoints (const json &root, ObjectModel &model, const PartNames &names)
{
  const json *joints = optionalKey (root, "joints");
  if (joints == nullptr)
    return;
  requireArray (*joints, "joints");
  std::map<std::string, std::size_t> child_of;
  for (std::size_t i = 0; i < joints->size (); ++i)
  {
    const std::string path = "joints[" + std::to_string (i) + "]";
    const json &jj = requireObject ((*joints)[i], path);
    checkKeys (jj, path, {"parent", "child", "r_parent", "r_child", "type", "rotation_zyz_deg", "limits_zyz_deg"});
    Joint joint;
    joint.parent = getString (requireKey (jj, path, "parent"), path + ".parent");
    names.require (joint.parent, path + ".parent");
    joint.child = getString (requireKey (jj, path, "child"), path + ".child");
    names.require (joint.child, path + ".child");
    if (joint.child == joint.parent)
      fail (path + ".child", "a part cannot be joined to itself (cycle)");
    if (joint.child == model.central_part)
      fail (path + ".child", "the central part " + quoteName (joint.child) + " cannot be a joint's child");
    const auto prev = child_of.find (joint.child);
    if (prev != child_of.end ())
      fail (path + ".child", "part " + quoteName (joint.child) + " is already the child of joints[" +
                                 std::to_string (prev->second) + "]");
    child_of[joint.child] = i;
    joint.parent_offset = getVector3 (requireKey (jj, path, "r_parent"), path + ".r_parent");
    joint.child_offset = getVector3 (requireKey (jj, path, "r_child"), path + ".r_child");
    const std::string type = getString (requireKey (jj, path, "type"), path + ".type");
    if (type == "rigid")
      joint.type = JointType::RIGID;
    else if (type == "flexible")
      joint.type = JointType::FLEXIBLE;
    else
      fail (path + ".type", "unknown joint type " + quoteName (type) + " (expected 'rigid' or 'flexible')");
    if (const json *rot = optionalKey (jj, "rotation_zyz_deg"))
    {
      if (joint.type != JointType::RIGID)
        fail (path + ".rotation_zyz_deg", "only rigid joints have a fixed rotation");
      joint.rotation_zyz = getVector3 (*rot, path + ".rotation_zyz_deg") * kDegToRad;
    }
    if (const json *lim = optionalKey (jj, "limits_zyz_deg"))
    {
      if (joint.type != JointType::FLEXIBLE)
        fail (path + ".limits_zyz_deg", "only flexible joints have limits");
      requireArray (*lim, path + ".limits_zyz_deg", 3);
      std::array<Interval, 3> limits;
      for (int k = 0; k < 3; ++k)
      {
        Interval deg = getInterval ((*lim)[k], path + ".limits_zyz_deg[" + std::to_string (k) + "]", false);
        limits[k] = Interval {deg.min * kDegToRad, deg.max * kDegToRad};
      }
      joint.limits = limits;
    }
    model.joints.push_back (joint);
  }
}

/** The joints must form a tree rooted at the central part that spans all parts. */
void
checkTree (const ObjectModel &model)
{
  std::set<std::string> reached {model.central_part};
  std::vector<std::string> frontier {model.central_part};
  while (!frontier.empty ())
  {
    const std::string current = frontier.back ();
    frontier.pop_back ();
    for (const Joint &j : model.joints)
      if (j.parent == current && reached.insert (j.child).second)
        frontier.push_back (j.child);
  }
  for (std::size_t i = 0; i < model.parts.size (); ++i)
    if (reached.count (model.parts[i].name) == 0)
    {
      const Joint *pj = model.parentJoint (model.parts[i].name);
      fail ("parts[" + std::to_string (i) + "]",
            "part " + quoteName (model.parts[i].name) + " is not connected to the central part " +
                quoteName (model.central_part) +
                (pj != nullptr ? " (its joints form a cycle or a separate tree)" : " (it is no joint's child)"));
    }
}

void
parseSearchOrder (const json &root, ObjectModel &model, const PartNames &names)
{
  const json &order = requireKey (root, "", "search_order");
  requireArray (order, "search_order");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < order.size (); ++i)
  {
    const std::string path = "search_order[" + std::to_string (i) + "]";
    const std::string name = getString (order[i], path);
    names.require (name, path);
    if (!seen.insert (name).second)
      fail (path, "part " + quoteName (name) + " is listed twice (must be a permutation of the parts)");
    model.search_order.push_back (name);
  }
  if (model.search_order.size () != model.parts.size ())
    for (const ModelPart &p : model.parts)
      if (seen.count (p.name) == 0)
        fail ("search_order", "part " + quoteName (p.name) + " is missing (must be a permutation of the parts)");
}

void
parseConstraints (const json &root, ObjectModel &model, const PartNames &names)
{
  const json *constraints = optionalKey (root, "constraints");
  if (constraints == nullptr)
    return;
  requireObject (*constraints, "constraints");
  std::map<std::string, std::size_t> order_pos;
  for (std::size_t i = 0; i < model.search_order.size (); ++i)
    order_pos[model.search_order[i]] = i;
  for (auto it = constraints->begin (); it != constraints->end (); ++it)
  {
    const std::string part = it.key ();
    const std::string path = "constraints." + part;
    names.require (part, path);
    const json &c = requireObject (it.value (), path);
    checkKeys (c, path, {"volume", "extended_volume", "size", "shape", "distance"});
    PartConstraints pc;
    if (const json *v = optionalKey (c, "volume"))
      pc.volume = getInterval (*v, path + ".volume", true);
    if (const json *ev = optionalKey (c, "extended_volume"))
    {
      const std::string ep = path + ".extended_volume";
      requireObject (*ev, ep);
      checkKeys (*ev, ep, {"range", "distance"});
      pc.extended_volume = getInterval (requireKey (*ev, ep, "range"), ep + ".range", true);
      pc.extended_distance = getNumber (requireKey (*ev, ep, "distance"), ep + ".distance");
      if (pc.extended_distance <= 0.0)
        fail (ep + ".distance", "distance must be positive");
    }
    if (const json *s = optionalKey (c, "size"))
    {
      requireArray (*s, path + ".size", 3);
      for (int k = 0; k < 3; ++k)
        if (!(*s)[k].is_null ())
          pc.size[k] = getInterval ((*s)[k], path + ".size[" + std::to_string (k) + "]", true);
    }
    if (const json *h = optionalKey (c, "shape"))
    {
      requireArray (*h, path + ".shape", 2);
      for (int k = 0; k < 2; ++k)
        if (!(*h)[k].is_null ())
          pc.shape[k] = getInterval ((*h)[k], path + ".shape[" + std::to_string (k) + "]", true);
    }
    if (const json *d = optionalKey (c, "distance"))
    {
      requireArray (*d, path + ".distance");
      std::set<std::string> others;
      for (std::size_t i = 0; i < d->size (); ++i)
      {
        const std::string dp = path + ".distance[" + std::to_string (i) + "]";
        const json &entry = requireObject ((*d)[i], dp);
        checkKeys (entry, dp, {"to", "range"});
        DistanceConstraint dc;
        dc.other = getString (requireKey (entry, dp, "to"), dp + ".to");
        names.require (dc.other, dp + ".to");
        if (order_pos.at (dc.other) >= order_pos.at (part))
          fail (dp + ".to", "part " + quoteName (dc.other) + " does not come before " + quoteName (part) +
                                " in search_order");
        if (!others.insert (dc.other).second)
          fail (dp + ".to", "duplicate distance constraint to " + quoteName (dc.other));
        dc.distance = getInterval (requireKey (entry, dp, "range"), dp + ".range", true);
        pc.distances.push_back (dc);
      }
    }
    model.constraints[part] = pc;
  }
}

void
parseVerification (const json &root, ObjectModel &model, const PartNames &names)
{
  const json *ver = optionalKey (root, "verification");
  if (ver == nullptr)
    return;
  requireObject (*ver, "verification");
  checkKeys (*ver, "verification",
             {"min_real_matches", "min_connected_matches", "max_fit_error", "max_pole_displacement",
              "max_rigid_angle_deg", "score_margin", "open_joint_samples", "up_axis", "max_up_angle_deg"});
  VerificationParameters &vp = model.verification;
  if (const json *p = optionalKey (*ver, "min_real_matches"))
  {
    const long long v = getInteger (*p, "verification.min_real_matches");
    if (v < 1 || v > static_cast<long long> (model.parts.size ()))
      fail ("verification.min_real_matches",
            "must be in [1, " + std::to_string (model.parts.size ()) + "] (the number of parts)");
    vp.min_real_matches = static_cast<int> (v);
  }
  if (const json *p = optionalKey (*ver, "min_connected_matches"))
  {
    const long long v = getInteger (*p, "verification.min_connected_matches");
    if (v < 0 || v > vp.min_real_matches)
      fail ("verification.min_connected_matches",
            "must be in [0, " + std::to_string (vp.min_real_matches) + "] (0 to min_real_matches)");
    vp.min_connected_matches = static_cast<int> (v);
  }
  if (const json *e = optionalKey (*ver, "max_fit_error"))
  {
    vp.max_fit_error = getNumber (*e, "verification.max_fit_error");
    if (vp.max_fit_error <= 0.0)
      fail ("verification.max_fit_error", "must be positive");
  }
  if (const json *d = optionalKey (*ver, "max_pole_displacement"))
  {
    requireObject (*d, "verification.max_pole_displacement");
    for (auto it = d->begin (); it != d->end (); ++it)
    {
      const std::string path = "verification.max_pole_displacement." + it.key ();
      names.require (it.key (), path);
      const double v = getNumber (it.value (), path);
      if (v < 0.0)
        fail (path, "distance must not be negative");
      vp.max_pole_displacement[it.key ()] = v;
    }
  }
  if (const json *a = optionalKey (*ver, "max_rigid_angle_deg"))
  {
    const double deg = getNumber (*a, "verification.max_rigid_angle_deg");
    if (deg < 0.0 || deg > 180.0)
      fail ("verification.max_rigid_angle_deg", "must be in [0, 180] degrees");
    vp.max_rigid_angle = deg * kDegToRad;
  }
  if (const json *m = optionalKey (*ver, "score_margin"))
  {
    vp.score_margin = getNumber (*m, "verification.score_margin");
    if (!(vp.score_margin >= 0.0 && vp.score_margin <= 1.0))
      fail ("verification.score_margin", "must be in [0, 1] (1 = no score threshold)");
  }
  if (const json *o = optionalKey (*ver, "open_joint_samples"))
  {
    const long long v = getInteger (*o, "verification.open_joint_samples");
    if (v < 0 || v > 1000)
      fail ("verification.open_joint_samples", "must be an integer in [0, 1000] (0 = open joints not checked)");
    vp.open_joint_samples = static_cast<int> (v);
  }
  const json *up = optionalKey (*ver, "up_axis");
  const json *up_angle = optionalKey (*ver, "max_up_angle_deg");
  if (up_angle != nullptr && up == nullptr)
    fail ("verification.max_up_angle_deg", "needs verification.up_axis");
  if (up != nullptr)
  {
    const Eigen::Vector3d axis = getVector3 (*up, "verification.up_axis");
    if (!(axis.norm () > 1e-9))
      fail ("verification.up_axis", "must not be the zero vector");
    vp.up_axis = axis.normalized ();
    if (up_angle != nullptr)
    {
      const double deg = getNumber (*up_angle, "verification.max_up_angle_deg");
      if (deg < 0.0 || deg > 180.0)
        fail ("verification.max_up_angle_deg", "must be in [0, 180] degrees");
      vp.max_up_angle = deg * kDegToRad;
    }
  }
}

void
parseRoot (const json &root, ObjectModel &model)
{
  requireObject (root, "");
  checkKeys (root, "",
             {"format", "version", "name", "units", "description", "parts", "central_part", "joints",
              "search_order", "constraints", "verification"});
  const std::string format = getString (requireKey (root, "", "format"), "format");
  if (format != kFormat)
    fail ("format", "expected " + quoteName (kFormat) + ", got " + quoteName (format));
  const json &version = requireKey (root, "", "version");
  if (getInteger (version, "version") != kVersion)
    fail ("version", "unsupported version " + version.dump () + " (supported: 1)");
  model.name = getString (requireKey (root, "", "name"), "name");
  model.units = getString (requireKey (root, "", "units"), "units");
  if (model.units != "mm" && model.units != "cm" && model.units != "m")
    fail ("units", "unknown unit " + quoteName (model.units) + " (expected 'mm', 'cm' or 'm')");
  if (const json *d = optionalKey (root, "description"))
    getString (*d, "description", true);

  PartNames names;
  parseParts (root, model, names);
  model.central_part = getString (requireKey (root, "", "central_part"), "central_part");
  names.require (model.central_part, "central_part");
  parseJoints (root, model, names);
  checkTree (model);
  parseSearchOrder (root, model, names);
  parseConstraints (root, model, names);
  parseVerification (root, model, names);
}

/** SAX consumer that accepts everything and records where parsing fails. */
class ErrorPositionSax : public nlohmann::json_sax<json>
{
public:
  std::size_t position {std::string::npos};
  bool null () override { return true; }
  bool boolean (bool) override { return true; }
  bool number_integer (number_integer_t) override { return true; }
  bool number_unsigned (number_unsigned_t) override { return true; }
  bool number_float (number_float_t, const string_t &) override { return true; }
  bool string (string_t &) override { return true; }
  bool binary (binary_t &) override { return true; }
  bool start_object (std::size_t) override { return true; }
  bool key (string_t &) override { return true; }
  bool end_object () override { return true; }
  bool start_array (std::size_t) override { return true; }
  bool end_array () override { return true; }
  bool parse_error (std::size_t pos, const std::string &token, const nlohmann::detail::exception &) override
  {
    // pos counts the characters read (just past the offending token): point at the token's start.
    position = pos >= token.size () ? pos - token.size () : pos;
    return false;
  }
};

/** " at line L, column C (byte B)" of the first JSON error in \a text, or "" if unknown. */
std::string
errorPosition (const std::string &text)
{
  try
  {
    ErrorPositionSax sax;
    json::sax_parse (text, &sax);
    if (sax.position == std::string::npos)
      return "";
    const std::size_t end = std::min (sax.position, text.size ());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < end; ++i)
    {
      if (text[i] == '\n')
      {
        ++line;
        column = 1;
      }
      else
        ++column;
    }
    return " at line " + std::to_string (line) + ", column " + std::to_string (column) + " (byte " +
           std::to_string (sax.position) + ")";
  }
  catch (...)
  {
    return "";
  }
}

nlohmann::ordered_json
intervalJson (const Interval &i, double scale = 1.0)
{
  return nlohmann::ordered_json::array ({i.min * scale, i.max * scale});
}

nlohmann::ordered_json
vectorJson (const Eigen::Vector3d &v, double scale = 1.0)
{
  return nlohmann::ordered_json::array ({v[0] * scale, v[1] * scale, v[2] * scale});
}
} // namespace

int
ObjectModel::partIndex (const std::string &part_name) const
{
  for (std::size_t i = 0; i < parts.size (); ++i)
    if (parts[i].name == part_name)
      return static_cast<int> (i);
  return -1;
}

const Joint *
ObjectModel::parentJoint (const std::string &part_name) const
{
  for (const Joint &j : joints)
    if (j.child == part_name)
      return &j;
  return nullptr;
}

bool
parseObjectModel (const std::string &json_text, ObjectModel &model, std::string &error)
{
  try
  {
    json root;
    try
    {
      root = json::parse (json_text);
    }
    catch (const json::parse_error &e)
    {
      // e.what () already carries the line/column; add the byte offset for tools.
      error = "not valid JSON (at byte " + std::to_string (e.byte) + "): " + e.what ();
      return false;
    }
    catch (const json::exception &e)
    {
      // e.g. out_of_range.406 "number overflow parsing '1e400'": the exception has no position, so find it
      // with a second, recording pass.
      error = "not valid JSON" + errorPosition (json_text) + ": " + e.what ();
      if (e.id == 406)
        error += " (numbers must be finite)";
      return false;
    }
    ObjectModel parsed;
    parseRoot (root, parsed);
    model = std::move (parsed);
    error.clear ();
    return true;
  }
  catch (const SchemaError &e)
  {
    error = e.message;
  }
  catch (const std::exception &e)
  {
    error = std::string ("invalid object model: ") + e.what ();
  }
  catch (...)
  {
    error = "invalid object model: unknown error";
  }
  return false;
}

bool
loadObjectModel (const std::string &path, ObjectModel &model, std::string &error)
{
  try
  {
    std::error_code ec;
    if (std::filesystem::is_directory (path, ec))
    {
      error = path + ": is a directory, not an object model file";
      return false;
    }
    std::ifstream in (path, std::ios::binary);
    if (!in)
    {
      error = path + ": cannot open file (missing or unreadable)";
      return false;
    }
    std::ostringstream buffer;
    buffer << in.rdbuf ();
    if (in.bad ())
    {
      error = path + ": read error";
      return false;
    }
    std::string inner;
    if (!parseObjectModel (buffer.str (), model, inner))
    {
      error = path + ": " + inner;
      return false;
    }
    error.clear ();
    return true;
  }
  catch (const std::exception &e)
  {
    error = path + ": " + e.what ();
  }
  catch (...)
  {
    error = path + ": unknown error";
  }
  return false;
}

std::string
toJson (const ObjectModel &model)
{
  using ojson = nlohmann::ordered_json;
  try
  {
    ojson root;
    root["format"] = kFormat;
    root["version"] = kVersion;
    root["name"] = model.name;
    root["units"] = model.units;
    ojson parts = ojson::array ();
    for (const ModelPart &p : model.parts)
    {
      ojson jp;
      jp["name"] = p.name;
      jp["a"] = vectorJson (p.size);
      jp["e"] = ojson::array ({p.e1, p.e2});
      parts.push_back (jp);
    }
    root["parts"] = parts;
    root["central_part"] = model.central_part;
    ojson joints = ojson::array ();
    for (const Joint &j : model.joints)
    {
      ojson jj;
      jj["parent"] = j.parent;
      jj["child"] = j.child;
      jj["r_parent"] = vectorJson (j.parent_offset);
      jj["r_child"] = vectorJson (j.child_offset);
      jj["type"] = j.type == JointType::RIGID ? "rigid" : "flexible";
      if (j.type == JointType::RIGID)
        jj["rotation_zyz_deg"] = vectorJson (j.rotation_zyz, kRadToDeg);
      else if (j.limits)
      {
        ojson lim = ojson::array ();
        for (const Interval &i : *j.limits)
          lim.push_back (intervalJson (i, kRadToDeg));
        jj["limits_zyz_deg"] = lim;
      }
      joints.push_back (jj);
    }
    root["joints"] = joints;
    root["search_order"] = model.search_order;
    ojson constraints = ojson::object ();
    // Constraints in search order (then any others) for readability.
    std::vector<std::string> keys = model.search_order;
    for (const auto &kv : model.constraints)
      if (std::find (keys.begin (), keys.end (), kv.first) == keys.end ())
        keys.push_back (kv.first);
    for (const std::string &name : keys)
    {
      const auto it = model.constraints.find (name);
      if (it == model.constraints.end ())
        continue;
      const PartConstraints &pc = it->second;
      ojson jc = ojson::object ();
      if (pc.volume)
        jc["volume"] = intervalJson (*pc.volume);
      if (pc.extended_volume)
        jc["extended_volume"] = {{"range", intervalJson (*pc.extended_volume)}, {"distance", pc.extended_distance}};
      if (pc.size[0] || pc.size[1] || pc.size[2])
      {
        ojson s = ojson::array ();
        for (const auto &i : pc.size)
          s.push_back (i ? ojson (intervalJson (*i)) : ojson (nullptr));
        jc["size"] = s;
      }
      if (pc.shape[0] || pc.shape[1])
      {
        ojson s = ojson::array ();
        for (const auto &i : pc.shape)
          s.push_back (i ? ojson (intervalJson (*i)) : ojson (nullptr));
        jc["shape"] = s;
      }
      if (!pc.distances.empty ())
      {
        ojson d = ojson::array ();
        for (const DistanceConstraint &dc : pc.distances)
          d.push_back ({{"to", dc.other}, {"range", intervalJson (dc.distance)}});
        jc["distance"] = d;
      }
      constraints[name] = jc;
    }
    root["constraints"] = constraints;
    ojson ver;
    ver["min_real_matches"] = model.verification.min_real_matches;
    if (model.verification.min_connected_matches > 0)
      ver["min_connected_matches"] = model.verification.min_connected_matches;
    ver["max_fit_error"] = model.verification.max_fit_error;
    ojson poles = ojson::object ();
    for (const auto &kv : model.verification.max_pole_displacement)
      poles[kv.first] = kv.second;
    ver["max_pole_displacement"] = poles;
    ver["max_rigid_angle_deg"] = model.verification.max_rigid_angle * kRadToDeg;
    if (model.verification.score_margin < 1.0)
      ver["score_margin"] = model.verification.score_margin;
    if (model.verification.open_joint_samples > 0)
      ver["open_joint_samples"] = model.verification.open_joint_samples;
    if (model.verification.up_axis)
    {
      const Eigen::Vector3d &u = *model.verification.up_axis;
      ver["up_axis"] = ojson::array ({u.x (), u.y (), u.z ()});
      ver["max_up_angle_deg"] = model.verification.max_up_angle * kRadToDeg;
    }
    root["verification"] = ver;
    // Non-finite numbers (only possible for a model built in code) would be written as null and rejected
    // when read back; replace invalid UTF-8 instead of throwing.
    return root.dump (2, ' ', false, ojson::error_handler_t::replace) + "\n";
  }
  catch (...)
  {
    return std::string ();
  }
}

} // namespace superquadric
} // namespace pcl

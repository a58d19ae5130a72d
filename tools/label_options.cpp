#include "label_options.h"

#include <sstream>

namespace pcl_sq_tools
{
namespace
{
/** Decimal digits only, at most \a max_digits of them, as a number. */
bool
parseDigits (const std::string &text, std::size_t max_digits, unsigned long long &value)
{
  if (text.empty () || text.size () > max_digits || text.find_first_not_of ("0123456789") != std::string::npos)
    return false;
  value = 0;
  for (char c : text)
    value = value * 10 + static_cast<unsigned long long> (c - '0');
  return true;
}

/** One label in [0, 2^32). */
bool
parseLabel (const std::string &text, std::uint32_t &label)
{
  unsigned long long v = 0;
  if (!parseDigits (text, 10, v) || v > 0xffffffffull)
    return false;
  label = static_cast<std::uint32_t> (v);
  return true;
}
} // namespace

bool
parseLabelList (const std::string &text, std::vector<std::uint32_t> &out)
{
  out.clear ();
  if (text == "none")
    return true;
  if (text.empty () || text.back () == ',')
    return false;
  std::stringstream ss (text);
  std::string item;
  while (std::getline (ss, item, ','))
  {
    std::uint32_t label = 0;
    if (!parseLabel (item, label))
      return false;
    out.push_back (label);
  }
  return !out.empty ();
}

bool
parseGtMap (const std::string &text, std::function<std::uint32_t (std::uint32_t)> &map)
{
  map = nullptr;
  if (text == "none")
    return true;
  unsigned long long divisor = 0;
  if (text.compare (0, 3, "div") != 0 || !parseDigits (text.substr (std::min<std::size_t> (3, text.size ())), 9, divisor) ||
      divisor == 0)
    return false;
  const auto d = static_cast<std::uint32_t> (divisor);
  map = [d] (std::uint32_t l) { return l / d; };
  return true;
}

bool
parseLabelGroups (const std::string &text, std::map<std::uint32_t, std::uint32_t> &out)
{
  out.clear ();
  if (text == "none")
    return true;
  if (text.empty () || text.back () == ',')
    return false;
  std::stringstream groups (text);
  std::string group;
  while (std::getline (groups, group, ','))
  {
    if (group.empty () || group.back () == '+')
      return false;
    std::stringstream members (group);
    std::string item;
    std::uint32_t first = 0;
    std::size_t count = 0;
    while (std::getline (members, item, '+'))
    {
      std::uint32_t label = 0;
      if (!parseLabel (item, label))
        return false;
      if (count++ == 0)
        first = label;
      if (!out.emplace (label, first).second) // in this group or an earlier one already
        return false;
    }
    if (count < 2)
      return false;
  }
  return !out.empty ();
}
} // namespace pcl_sq_tools

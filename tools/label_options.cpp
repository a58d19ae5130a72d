#include "label_options.h"

#include <sstream>
#include <string>
#include <vector>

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

/** The items of \a text between separators; false when it is empty or ends with one (an empty last item). Empty
  * items elsewhere are kept (and fail as labels). */
bool
splitItems (const std::string &text, char separator, std::vector<std::string> &items)
{
  items.clear ();
  if (text.empty () || text.back () == separator)
    return false;
  std::stringstream ss (text);
  std::string item;
  while (std::getline (ss, item, separator))
    items.push_back (item);
  return true;
}
} // namespace

bool
parseLabelList (const std::string &text, std::vector<std::uint32_t> &out)
{
  out.clear ();
  if (text == "none")
    return true;
  std::vector<std::string> items;
  if (!splitItems (text, ',', items))
    return false;
  for (const std::string &item : items)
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
  std::vector<std::string> groups, members;
  if (!splitItems (text, ',', groups))
    return false;
  for (const std::string &group : groups)
  {
    if (!splitItems (group, '+', members) || members.size () < 2)
      return false;
    std::uint32_t first = 0;
    for (std::size_t k = 0; k < members.size (); ++k)
    {
      std::uint32_t label = 0;
      if (!parseLabel (members[k], label))
        return false;
      if (k == 0)
        first = label;
      if (!out.emplace (label, first).second) // in this group or an earlier one already
        return false;
    }
  }
  return !out.empty ();
}
} // namespace pcl_sq_tools

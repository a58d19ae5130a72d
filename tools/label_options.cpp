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
    unsigned long long v = 0;
    if (!parseDigits (item, 10, v) || v > 0xffffffffull)
      return false;
    out.push_back (static_cast<std::uint32_t> (v));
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
} // namespace pcl_sq_tools

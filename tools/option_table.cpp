/*
 * pcl_sq_tools::OptionTable (see option_table.h).
 */
#include "option_table.h"

#include <pcl/console/print.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace pcl_sq_tools
{
std::string
formatDefault (double value)
{
  char text[64];
  std::snprintf (text, sizeof (text), "%g", value);
  return text;
}

namespace
{
/** The whole of \a text as a finite double. */
bool
toDouble (const std::string &text, double &value)
{
  if (text.empty ())
    return false;
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod (text.c_str (), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite (v))
    return false;
  value = v;
  return true;
}

/** The whole of \a text as an int. */
bool
toInt (const std::string &text, int &value)
{
  if (text.empty ())
    return false;
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol (text.c_str (), &end, 10);
  if (errno != 0 || *end != '\0' || v < -2147483647L || v > 2147483647L)
    return false;
  value = static_cast<int> (v);
  return true;
}

std::string
rangeText (double low, bool low_inclusive, double high)
{
  if (low <= -1e300)
    return "<= " + formatDefault (high);
  if (high >= 1e300)
    return (low_inclusive ? ">= " : "> ") + formatDefault (low);
  return (low_inclusive ? "in [" : "in (") + formatDefault (low) + ", " + formatDefault (high) + "]";
}

std::string
lowered (std::string text)
{
  for (char &c : text)
    c = static_cast<char> (std::tolower (static_cast<unsigned char> (c)));
  return text;
}
} // namespace

OptionTable::OptionTable (std::string tool, std::string usage) : tool_ (std::move (tool)), usage_ (std::move (usage))
{}

OptionTable::Entry &
OptionTable::push (Entry entry)
{
  if (!entry.name.empty () && find (entry.name))
    throw std::logic_error (tool_ + ": option " + entry.name + " declared twice");
  entries_.push_back (std::move (entry));
  return entries_.back ();
}

const OptionTable::Entry *
OptionTable::find (const std::string &name) const
{
  for (const Entry &e : entries_)
    if (!e.name.empty () && e.name == name)
      return &e;
  return nullptr;
}

OptionTable &
OptionTable::section (const std::string &title)
{
  Entry e;
  e.help = title;
  push (std::move (e));
  return *this;
}

OptionTable &
OptionTable::add (const std::string &name, const std::string &placeholder, double &value, const std::string &help,
                  double low, double high)
{
  return addDouble (name, placeholder, value, help, low, true, high);
}

OptionTable &
OptionTable::add (const std::string &name, const std::string &placeholder, double &value, const std::string &help,
                  Above low, double high)
{
  return addDouble (name, placeholder, value, help, low.value, false, high);
}

OptionTable &
OptionTable::addDouble (const std::string &name, const std::string &placeholder, double &value,
                        const std::string &help, double low, bool low_inclusive, double high)
{
  return custom (name, placeholder, help, formatDefault (value),
                 [&value, low, low_inclusive, high] (const std::string &text, std::string &why) {
                   double v = 0.0;
                   if (!toDouble (text, v))
                   {
                     why = "needs a finite number, got '" + text + "'";
                     return false;
                   }
                   if (v < low || (!low_inclusive && v == low) || v > high)
                   {
                     why = "must be " + rangeText (low, low_inclusive, high) + ", got " + text;
                     return false;
                   }
                   value = v;
                   return true;
                 });
}

OptionTable &
OptionTable::add (const std::string &name, const std::string &placeholder, int &value, const std::string &help,
                  int low, int high)
{
  return custom (name, placeholder, help, std::to_string (value),
                 [&value, low, high] (const std::string &text, std::string &why) {
                   int v = 0;
                   if (!toInt (text, v))
                   {
                     why = "needs a whole number, got '" + text + "'";
                     return false;
                   }
                   if (v < low || v > high)
                   {
                     why = "must be " + rangeText (low, true, high) + ", got " + text;
                     return false;
                   }
                   value = v;
                   return true;
                 });
}

OptionTable &
OptionTable::add (const std::string &name, const std::string &placeholder, std::string &value,
                  const std::string &help)
{
  return custom (name, placeholder, help, value, [&value] (const std::string &text, std::string &why) {
    if (text.empty ())
    {
      why = "needs a value";
      return false;
    }
    value = text;
    return true;
  });
}

OptionTable &
OptionTable::add (const std::string &name, bool &value, const std::string &help)
{
  return custom (name, "0|1", help, value ? "1" : "0", [&value] (const std::string &text, std::string &why) {
    if (text != "0" && text != "1")
    {
      why = "must be 0 or 1, got '" + text + "'";
      return false;
    }
    value = text == "1";
    return true;
  });
}

OptionTable &
OptionTable::flag (const std::string &name, bool &value, const std::string &help)
{
  Entry e;
  e.name = name;
  e.help = help;
  e.flag = &value;
  push (std::move (e));
  return *this;
}

OptionTable &
OptionTable::custom (const std::string &name, const std::string &placeholder, const std::string &help,
                     const std::string &default_text, std::function<bool (const std::string &, std::string &)> parse)
{
  Entry e;
  e.name = name;
  e.placeholder = placeholder;
  e.help = help;
  e.default_text = default_text;
  e.parse = std::move (parse);
  push (std::move (e));
  return *this;
}

OptionTable &
OptionTable::showDefault (const std::string &name, const std::string &text)
{
  for (Entry &e : entries_)
    if (!e.name.empty () && e.name == name)
    {
      e.default_text = text;
      return *this;
    }
  throw std::logic_error (tool_ + ": showDefault of an undeclared option " + name);
}

OptionTable &
OptionTable::experimental ()
{
  if (!entries_.empty ())
    entries_.back ().experimental = true;
  return *this;
}

int
OptionTable::handleHelp (int argc, char **argv) const
{
  bool help = argc < 2, experimental = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    help = help || arg == "-h" || arg == "--help";
    experimental = experimental || arg == "-help_experimental";
  }
  if (!help && !experimental)
    return -1;
  printHelp (experimental);
  return argc < 2 ? 1 : 0;
}

bool
OptionTable::parse (int argc, char **argv, std::vector<std::string> &positional)
{
  auto fail = [this] (const std::string &message) {
    pcl::console::print_error ("[%s] error: %s\n", tool_.c_str (), message.c_str ());
    return false;
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg.size () < 2 || arg[0] != '-')
    {
      positional.push_back (arg);
      continue;
    }
    Entry *entry = nullptr;
    for (Entry &e : entries_)
      if (!e.name.empty () && e.name == arg)
        entry = &e;
    if (!entry)
      return fail ("unknown option '" + arg + "' (see -h)");
    if (entry->given)
      return fail (arg + " given twice");
    entry->given = true;
    if (entry->flag)
    {
      *entry->flag = true;
      continue;
    }
    if (i + 1 >= argc)
      return fail (arg + " needs a value (" + entry->placeholder + ")");
    std::string why;
    if (!entry->parse (argv[++i], why))
      return fail (arg + " " + why);
  }
  return true;
}

bool
OptionTable::given (const std::string &name) const
{
  const Entry *e = find (name);
  return e && e->given;
}

void
OptionTable::printHelp (bool experimental) const
{
  pcl::console::print_info ("%s\n", usage_.c_str ());
  bool hidden = false;
  for (const Entry &e : entries_)
  {
    if (e.name.empty ())
    {
      pcl::console::print_info ("%s\n", e.help.c_str ());
      continue;
    }
    if (e.experimental != experimental)
    {
      hidden = hidden || e.experimental;
      continue;
    }
    const std::string head = e.name + (e.placeholder.empty () ? "" : " " + e.placeholder);
    const std::string tail = e.flag || e.default_text.empty () ? "" : " (default: " + e.default_text + ")";
    pcl::console::print_info ("  %-20s %s%s\n", head.c_str (), e.help.c_str (), tail.c_str ());
  }
  if (hidden)
    pcl::console::print_info ("  -help_experimental   options still under study\n");
  pcl::console::print_info ("  -h                   this help\n");
}

bool
hasExtension (const std::string &file, const std::string &extension)
{
  return file.size () > extension.size () &&
         lowered (file.substr (file.size () - extension.size ())) == lowered (extension);
}

std::vector<std::string>
withExtension (const std::vector<std::string> &positional, const std::string &extension)
{
  std::vector<std::string> out;
  for (const std::string &file : positional)
    if (hasExtension (file, extension))
      out.push_back (file);
  return out;
}
} // namespace pcl_sq_tools

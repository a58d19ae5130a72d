/*
 * A tool's options declared once (pcl_sq_tools::OptionTable): name, value, one help line and where the value goes.
 * The same table prints -h, parses the command line (an unknown option or a bad value is an error, never ignored)
 * and answers whether an option was given. Experimental options are hidden from -h and shown by
 * -help_experimental.
 *
 *   pcl_sq_tools::OptionTable options ("pcl_sq_x", "What it does.\n\nUsage: pcl_sq_x in.pcd out.pcd [options]\n");
 *   options.add ("-k", "N", k, "neighbours", 1, 1000);           // -h: "-k N   neighbours (default: 10)"
 *   options.add ("-radius", "R", radius, "search radius", OptionTable::Above {0.0});  // refuses R <= 0
 *   options.add ("-label", "L", label, "only label L", 0).showDefault ("-label", "all points");
 *   if (const int status = options.handleHelp (argc, argv); status >= 0)
 *     return status;
 *   std::vector<std::string> files;
 *   if (!options.parse (argc, argv, files))
 *     return 1;
 *   // then the checks across options, and of the positional files (hasExtension, withExtension)
 */
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace pcl_sq_tools
{
class OptionTable
{
public:
  /** \a tool names the tool in errors; \a usage is the first help line(s) (what it does, its synopsis). */
  OptionTable (std::string tool, std::string usage);

  /** A heading line in the help before the options added next (e.g. "Raw range image (segmented first):"). */
  OptionTable &
  section (const std::string &title);

  /** Options with a value, read into \a value, whose initial value is printed as the default. A value outside
    * [low, high] is refused (infinite bounds: no bound); a double must be finite. */
  OptionTable &
  add (const std::string &name, const std::string &placeholder, double &value, const std::string &help,
       double low = -1e300, double high = 1e300);
  /** A lower bound that is itself refused: add (..., Above {0.0}) takes only values > 0. */
  struct Above
  {
    double value;
  };
  /** A double in (low.value, high]. */
  OptionTable &
  add (const std::string &name, const std::string &placeholder, double &value, const std::string &help, Above low,
       double high = 1e300);
  OptionTable &
  add (const std::string &name, const std::string &placeholder, int &value, const std::string &help,
       int low = -2147483647, int high = 2147483647);
  OptionTable &
  add (const std::string &name, const std::string &placeholder, std::string &value, const std::string &help);
  /** A 0|1 option. */
  OptionTable &
  add (const std::string &name, bool &value, const std::string &help);
  /** A switch: no value, \a value set to true when given. */
  OptionTable &
  flag (const std::string &name, bool &value, const std::string &help);
  /** An option whose value \a parse takes (returns false with a reason in its second argument). */
  OptionTable &
  custom (const std::string &name, const std::string &placeholder, const std::string &help,
          const std::string &default_text, std::function<bool (const std::string &, std::string &)> parse);

  /** -h shows \a text as the default of option \a name instead of its variable's initial value: for a sentinel
    * ("all points" for -1, "all cores" for 0) or a default that depends on other options. */
  OptionTable &
  showDefault (const std::string &name, const std::string &text);

  /** Marks the option added last as experimental: hidden from -h, listed by -help_experimental. */
  OptionTable &
  experimental ();

  /** Help handling: with no argument, -h, --help or -help_experimental, prints the help and returns the exit status
    * (1 without arguments, else 0); otherwise -1 and the tool goes on. */
  int
  handleHelp (int argc, char **argv) const;

  /** Reads argv: options into their values, everything else (not starting with '-') into \a positional, in order.
    * An unknown option, a missing or bad value, or an option given twice prints "[tool] error: ..." and returns
    * false; values already read stay in place (nothing is written before parse returns). */
  bool
  parse (int argc, char **argv, std::vector<std::string> &positional);

  /** True when \a name was given on the command line (after parse). */
  bool
  given (const std::string &name) const;

  /** The help: usage, then one line per option (experimental ones only when \a experimental). */
  void
  printHelp (bool experimental = false) const;

private:
  struct Entry
  {
    std::string name;        // "-threshold"; empty for a section heading
    std::string placeholder; // "D"; empty for a switch
    std::string help;        // or the heading
    std::string default_text;
    std::function<bool (const std::string &, std::string &)> parse; // null for a switch
    bool *flag {nullptr};
    bool experimental {false};
    bool given {false};
  };
  Entry &
  push (Entry entry);
  const Entry *
  find (const std::string &name) const;
  OptionTable &
  addDouble (const std::string &name, const std::string &placeholder, double &value, const std::string &help,
             double low, bool low_inclusive, double high);

  std::string tool_;
  std::string usage_;
  std::vector<Entry> entries_;
};

/** A number as -h prints a default ("%g"). */
std::string
formatDefault (double value);

/** True when \a file is longer than \a extension (".pcd") and ends with it, ignoring case (as PCL's
  * parse_file_extension_argument). */
bool
hasExtension (const std::string &file, const std::string &extension);

/** The files of \a positional with \a extension (see hasExtension), in order: for tools whose files of different
  * kinds may come in any order; compare the sizes with positional.size () to refuse anything else. */
std::vector<std::string>
withExtension (const std::vector<std::string> &positional, const std::string &extension);
} // namespace pcl_sq_tools

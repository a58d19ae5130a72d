/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/io/pcd_validation.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace
{
std::vector<std::string>
tokens (const std::string &line)
{
  std::istringstream in (line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t)
    out.push_back (t);
  return out;
}

/** PCL's readHeader splits lines at ' ', '\t' and '\r' only, this tokenizer at any white space: a header line with
  * another control character (\v, \f, NUL, ...) could be read differently by the two, so it is refused. */
bool
hasStrayControlCharacter (const std::string &line)
{
  for (char c : line)
    if (static_cast<unsigned char> (c) < 0x20 && c != '\t' && c != '\r')
      return true;
  return false;
}

/** The header keywords in the order the PCD format prescribes (VERSION, skipped by PCL, aside; COLUMNS is an old
  * name of FIELDS). */
constexpr const char *kHeaderKeywords[] = {"FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH",
                                           "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

/** PCL 1.13's readHeader does not stop at the DATA line: it goes on reading lines as header lines while they are
  * empty, comments, or start with a header keyword (matched as a prefix: "SIZEx" is SIZE), and stops at the first
  * other line. Binary data that happens to hold such a line silently redefines the header behind the validation
  * (found by fuzz/fuzz_pcd_cloud.cpp: a "SIZE ... TYPE ..." pair after "DATA binary" crashed PCL's reader). True
  * when the lines after DATA (\a in is just past it) hold such a header line. */
bool
headerContinuesAfterData (std::istream &in)
{
  const auto starts_with = [] (const std::string &type, const char *keyword) {
    return type.compare (0, std::char_traits<char>::length (keyword), keyword) == 0;
  };
  std::string line;
  for (int n = 0; n < 100000 && std::getline (in, line); ++n)
  {
    if (line.empty ())
      continue;
    std::istringstream first (line);
    std::string type;
    first >> type;
    if (type.empty ())
      return false;
    if (type[0] == '#' || type.compare (0, 7, "VERSION") == 0)
      continue;
    if (starts_with (type, "COLUMNS"))
      return true;
    for (const char *keyword : kHeaderKeywords)
      if (starts_with (type, keyword))
        return true;
    return false;
  }
  return in.good (); // 100000 empty or comment lines: refuse rather than guess
}

/** The position of a header keyword in the order the PCD format prescribes (0 for other lines). PCL's reader
  * computes each field's offset and the point size from the SIZE, TYPE and COUNT lines as it meets them, and
  * sizes the data at POINTS: a SIZE line repeated after TYPE, or POINTS before COUNT, left fields wider than their
  * slots or the data shorter than the points, and the reader wrote past the end of it (found by
  * fuzz/fuzz_pcd_cloud.cpp). */
int
headerLineRank (const std::string &keyword)
{
  if (keyword == "COLUMNS")
    return 1;
  int rank = 0;
  for (const char *k : kHeaderKeywords)
  {
    ++rank;
    if (keyword == k)
      return rank;
  }
  return 0;
}

bool
toUnsigned (const std::string &s, std::uint64_t &value)
{
  if (s.empty () || s.size () > 12)
    return false;
  value = 0;
  for (char c : s)
  {
    if (c < '0' || c > '9')
      return false;
    value = value * 10 + static_cast<std::uint64_t> (c - '0');
  }
  return true;
}
} // namespace

bool
validatePCDFile (const std::string &path, std::string &error)
{
  std::ifstream in (path, std::ios::binary);
  if (!in)
  {
    error = "cannot open '" + path + "'";
    return false;
  }
  const std::string where = "'" + path + "' is not a valid PCD file: ";
  std::vector<std::string> fields, sizes, types, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data;
  std::string line;
  int last_rank = 0;
  for (int n = 0; n < 200 && std::getline (in, line); ++n)
  {
    if (line.size () > 65536)
      break;
    const bool raw_empty = line.empty ();
    if (!line.empty () && line.back () == '\r')
      line.pop_back ();
    if (hasStrayControlCharacter (line))
    {
      error = where + "control character in a header line";
      return false;
    }
    const std::vector<std::string> t = tokens (line);
    if (t.empty () && !raw_empty)
    {
      // PCL's readHeader skips only truly empty lines; one of white space alone ("\r" in a CRLF file, " ")
      // ends its header there, before FIELDS or DATA, and its reader then crashed (found by the fuzzers).
      error = where + "a header line of white space only (PCL's reader stops at it)";
      return false;
    }
    if (t.empty () || t[0][0] == '#')
      continue;
    const std::vector<std::string> rest (t.begin () + 1, t.end ());
    if (t[0] == "VERSION")
      continue;
    const int rank = headerLineRank (t[0]);
    if (rank > 0 && rank <= last_rank)
    {
      error = where + "header line '" + t[0] + "' repeated or out of order (a PCD header has FIELDS, SIZE, TYPE, "
              "COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS and DATA at most once each, in that order)";
      return false;
    }
    if (rank > 0)
      last_rank = rank;
    if (t[0] == "VIEWPOINT")
      continue;
    if (t[0] == "FIELDS" || t[0] == "COLUMNS")
      fields = rest;
    else if (t[0] == "SIZE")
      sizes = rest;
    else if (t[0] == "TYPE")
      types = rest;
    else if (t[0] == "COUNT")
      counts = rest;
    else if (t[0] == "WIDTH")
      have_width = rest.size () == 1 && toUnsigned (rest[0], width);
    else if (t[0] == "HEIGHT")
    {
      if (rest.size () != 1 || !toUnsigned (rest[0], height))
      {
        error = where + "bad HEIGHT";
        return false;
      }
    }
    else if (t[0] == "POINTS")
    {
      // PCL allocates what this line says: it must be valid (not just ignored, as a bad WIDTH is not).
      have_points = rest.size () == 1 && toUnsigned (rest[0], points);
      if (!have_points)
      {
        error = where + "bad POINTS";
        return false;
      }
    }
    else if (t[0] == "DATA")
    {
      data = rest.empty () ? "" : rest[0];
      break;
    }
    else
    {
      error = where + "unexpected header line '" + line.substr (0, 40) + "'";
      return false;
    }
  }
  if (data.empty ())
  {
    error = where + "no DATA line in the header";
    return false;
  }
  in.clear (); // a DATA line at the very end (no newline) leaves eofbit set, and tellg () would say -1
  const std::streampos data_start = in.tellg ();
  if (headerContinuesAfterData (in))
  {
    error = where + "header lines after the DATA line";
    return false;
  }
  in.clear ();
  in.seekg (data_start);
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
  {
    error = where + "unknown DATA kind '" + data + "'";
    return false;
  }
  if (fields.empty () || sizes.size () != fields.size () || types.size () != fields.size () ||
      (!counts.empty () && counts.size () != fields.size ()))
  {
    error = where + "FIELDS, SIZE, TYPE and COUNT do not match";
    return false;
  }
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < fields.size (); ++i)
  {
    std::uint64_t size = 0, count = 1;
    if (!toUnsigned (sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
    {
      error = where + "bad SIZE of field '" + fields[i] + "'";
      return false;
    }
    if ((types[i] != "F" && types[i] != "I" && types[i] != "U") || (types[i] == "F" && size != 4 && size != 8))
    {
      error = where + "bad TYPE of field '" + fields[i] + "' (F needs SIZE 4 or 8; I and U 1, 2, 4 or 8)";
      return false;
    }
    if (!counts.empty () && (!toUnsigned (counts[i], count) || count == 0 || count > 100000))
    {
      error = where + "bad COUNT of field '" + fields[i] + "'";
      return false;
    }
    point_bytes += size * count;
  }
  if (!have_width)
  {
    error = where + "missing or bad WIDTH";
    return false;
  }
  // PCL's reader counts points in an int and bytes in 32 bits.
  const std::uint64_t kMaxCount = 0x7fffffffull;
  if (width > kMaxCount || height > kMaxCount || points > kMaxCount || point_bytes > kMaxCount)
  {
    error = where + "WIDTH, HEIGHT, POINTS or the point size too large for PCL's reader";
    return false;
  }
  if (!have_points)
  {
    error = where + "no POINTS line (PCL's reader needs it)";
    return false;
  }
  if (width * height != points)
  {
    error = where + "WIDTH x HEIGHT does not match POINTS";
    return false;
  }
  if (points * point_bytes > 0xffffffffull)
  {
    error = where + "the data would exceed 4 GiB, too large for PCL's reader";
    return false;
  }
  const std::streampos start = data_start;
  in.seekg (0, std::ios::end);
  const std::uint64_t available = static_cast<std::uint64_t> (in.tellg () - start);
  // PCL allocates POINTS x the point size before it reads any data: a small file must not announce a huge
  // cloud. In ascii, every value takes at least two bytes (a digit and a separator).
  if (data == "ascii")
  {
    std::uint64_t values = 0;
    for (std::size_t i = 0; i < fields.size (); ++i)
    {
      std::uint64_t count = 1;
      if (!counts.empty ())
        toUnsigned (counts[i], count);
      values += count;
    }
    if (points * values * 2 > available + 1)
    {
      error = where + "truncated: the header announces " + std::to_string (points) + " points of " +
              std::to_string (values) + " values but only " + std::to_string (available) + " bytes follow";
      return false;
    }
    return true;
  }
  if (data == "binary" && available < points * point_bytes)
  {
    error = where + "truncated: the header announces " + std::to_string (points) + " points (" +
            std::to_string (points * point_bytes) + " bytes) but only " + std::to_string (available) +
            " bytes follow";
    return false;
  }
  if (data == "binary_compressed" && points > 0 && available < 8)
  {
    error = where + "truncated compressed data";
    return false;
  }
  if (data == "binary_compressed" && points > 0)
  {
    in.seekg (start);
    std::uint32_t compressed = 0, uncompressed = 0;
    in.read (reinterpret_cast<char *> (&compressed), 4);
    in.read (reinterpret_cast<char *> (&uncompressed), 4);
    // LZF expands at most about 100-fold (a 3-byte back reference copies at most 264 bytes).
    if (!in || compressed + 8ull > available || uncompressed != points * point_bytes ||
        uncompressed > 128ull * compressed + 1024)
    {
      error = where + "truncated or corrupt compressed data";
      return false;
    }
  }
  return true;
}

} // namespace superquadric
} // namespace pcl

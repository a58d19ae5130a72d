/*
 * validatePCDFile: what it must refuse before PCL's reader sees a file (regressions found by fuzz/).
 */
#include <pcl/superquadric/io/pcd_validation.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

using pcl::superquadric::validatePCDFile;

namespace
{
std::string
writeTemp (const std::string &name, const std::string &bytes)
{
  const std::string path = ::testing::TempDir () + "pcl_sq_validation_" + std::to_string (::getpid ()) + "_" + name;
  std::ofstream (path, std::ios::binary) << bytes;
  return path;
}

const std::string kHeader = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
} // namespace

TEST (PCDValidation, AcceptsWhatPCLWrites)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back (pcl::PointXYZ (1, 2, 3));
  cloud.push_back (pcl::PointXYZ (4, 5, 6));
  std::string error;
  for (int kind = 0; kind < 3; ++kind)
  {
    const std::string path = writeTemp ("pcl" + std::to_string (kind) + ".pcd", "");
    ASSERT_EQ (kind == 0   ? pcl::io::savePCDFileASCII (path, cloud)
               : kind == 1 ? pcl::io::savePCDFileBinary (path, cloud)
                           : pcl::io::savePCDFileBinaryCompressed (path, cloud),
               0);
    EXPECT_TRUE (validatePCDFile (path, error)) << kind << ": " << error;
    std::remove (path.c_str ());
  }
}

// PCL 1.13 goes on parsing header lines after DATA: binary data that reads "SIZE ...\nTYPE ..." redefined the
// fields behind the validation and crashed PCL's reader (fuzz/corpus/fuzz_pcd_cloud/crash-header-after-data.pcd).
TEST (PCDValidation, RefusesHeaderLinesAfterData)
{
  std::string error;
  const std::string data = "\nSIZE 4 4 4\nTYPE F N F\nCOUNT 1 1 1\n....";  // 24+ bytes: enough for 2 points
  const std::string path = writeTemp ("after_data.pcd", kHeader + "DATA binary\n" + data);
  EXPECT_FALSE (validatePCDFile (path, error));
  EXPECT_NE (error.find ("after the DATA line"), std::string::npos) << error;
  // The same bytes as data that does not look like a header line are fine.
  const std::string ok = writeTemp ("data_ok.pcd", kHeader + "DATA binary\n" + std::string (24, '\x01'));
  EXPECT_TRUE (validatePCDFile (ok, error)) << error;
  // Prefixes count, as in PCL: "POINTSX" is a POINTS line; comments are skipped, as PCL skips them.
  const std::string prefix = writeTemp ("prefix.pcd", kHeader + "DATA ascii\n# comment\nPOINTSX 7\n1 2 3\n4 5 6\n");
  EXPECT_FALSE (validatePCDFile (prefix, error));
  for (const std::string &p : {path, ok, prefix})
    std::remove (p.c_str ());
}

TEST (PCDValidation, RefusesDataLineAtEndOfFileAndControlCharacters)
{
  std::string error;
  const std::string at_end = writeTemp ("at_end.pcd", kHeader + "DATA binary");
  EXPECT_FALSE (validatePCDFile (at_end, error));
  std::string vt = kHeader;
  vt.replace (vt.find ("x y z"), 5, "x\vy z");
  const std::string control = writeTemp ("control.pcd", vt + "DATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_FALSE (validatePCDFile (control, error));
  for (const std::string &p : {at_end, control})
    std::remove (p.c_str ());
}

TEST (PCDValidation, RefusesTheFuzzerReproducers)
{
  std::string error;
  EXPECT_FALSE (validatePCDFile (PCL_SQ_SOURCE_DIR "/fuzz/corpus/fuzz_pcd_cloud/crash-header-after-data.pcd", error));
}

// PCL skips only empty header lines: a line of white space ("\r" of a CRLF file, " ") ends its header, and its
// reader then crashed (fuzz/corpus/*/crash-blank-header-line*.pcd).
TEST (PCDValidation, RefusesHeaderLinesOfWhiteSpace)
{
  std::string error;
  for (const std::string blank : {"\r", " ", "\t \r"})
  {
    const std::string path = writeTemp ("blank.pcd", "VERSION .7\n" + blank + "\n" + kHeader + "DATA ascii\n1 2 3\n4 5 6\n");
    EXPECT_FALSE (validatePCDFile (path, error)) << "blank line of " << blank.size () << " characters";
    std::remove (path.c_str ());
  }
  const std::string empty_lines = writeTemp ("empty_lines.pcd", "VERSION .7\n\n\n" + kHeader + "DATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_TRUE (validatePCDFile (empty_lines, error)) << error;
  std::remove (empty_lines.c_str ());
  for (const char *reproducer : {"/fuzz/corpus/fuzz_pcd_cloud/crash-blank-header-line.pcd",
                                 "/fuzz/corpus/fuzz_superquadric_pcd/crash-blank-header-line.pcd"})
    EXPECT_FALSE (validatePCDFile (PCL_SQ_SOURCE_DIR + std::string (reproducer), error)) << reproducer;
}

// PCL allocates POINTS x the point size before reading: a few bytes must not announce gigabytes.
TEST (PCDValidation, RefusesSmallFilesAnnouncingHugeClouds)
{
  std::string error;
  const std::string header = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000000\n"
                             "HEIGHT 1\nPOINTS 100000000\n";
  const std::string ascii = writeTemp ("huge_ascii.pcd", header + "DATA ascii\n1 2 3\n");
  EXPECT_FALSE (validatePCDFile (ascii, error));
  std::string compressed_bytes = header + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {16, 1200000000u};
  compressed_bytes.append (reinterpret_cast<const char *> (sizes), 8).append (16, '\0');
  const std::string compressed = writeTemp ("huge_compressed.pcd", compressed_bytes);
  EXPECT_FALSE (validatePCDFile (compressed, error));
  const std::string overflow = writeTemp ("overflow.pcd", "VERSION .7\nFIELDS x\nSIZE 4\nTYPE F\nCOUNT 1\n"
                                          "WIDTH 4294967297\nHEIGHT 1\nPOINTS 4294967297\nDATA ascii\n1\n");
  EXPECT_FALSE (validatePCDFile (overflow, error));
  const std::string float_size = writeTemp ("float2.pcd", "VERSION .7\nFIELDS x\nSIZE 2\nTYPE F\nCOUNT 1\n"
                                            "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1\n");
  EXPECT_FALSE (validatePCDFile (float_size, error));
  for (const std::string &p : {ascii, compressed, overflow, float_size})
    std::remove (p.c_str ());
}

// An unparsable POINTS line used to be ignored (POINTS taken as WIDTH x HEIGHT) while PCL's reader allocated
// what it says (fuzz/corpus/fuzz_pcd_cloud/crash-bad-points-line.pcd); a missing one is refused as PCL does.
TEST (PCDValidation, RefusesBadOrMissingPointsLine)
{
  std::string error;
  std::string bad = kHeader;
  bad.replace (bad.find ("POINTS 2"), 8, "POINTS 222222222222223");
  const std::string bad_path = writeTemp ("bad_points.pcd", bad + "DATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_FALSE (validatePCDFile (bad_path, error));
  std::string missing = kHeader;
  missing.erase (missing.find ("POINTS 2\n"), 9);
  const std::string missing_path = writeTemp ("no_points.pcd", missing + "DATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_FALSE (validatePCDFile (missing_path, error));
  EXPECT_FALSE (validatePCDFile (PCL_SQ_SOURCE_DIR "/fuzz/corpus/fuzz_pcd_cloud/crash-bad-points-line.pcd", error));
  for (const std::string &p : {bad_path, missing_path})
    std::remove (p.c_str ());
}

// PCL's reader takes the offsets and the point size from SIZE, TYPE and COUNT as it meets them and sizes the data
// at POINTS: a SIZE line repeated after TYPE left 8-byte fields in 4-byte slots and its compressed reader wrote
// past the data (fuzz/corpus/fuzz_pcd_cloud/crash-size-after-type.pcd); POINTS before COUNT sized the data for one
// value per field (crash-points-before-count.pcd). Header lines come once each, in the format's order.
TEST (PCDValidation, RefusesHeaderLinesRepeatedOrOutOfOrder)
{
  std::string error;
  const std::string body = "DATA ascii\n1 2 3\n4 5 6\n";
  std::vector<std::string> bad;
  for (const auto &edit : std::vector<std::pair<std::string, std::string>>{
           {"TYPE F F F\n", "TYPE F F F\nSIZE 4 4 4\n"},           // SIZE repeated after TYPE
           {"FIELDS x y z\n", "FIELDS x y z w\nFIELDS x y z\n"},   // FIELDS repeated
           {"COUNT 1 1 1\n", "COUNT 1 1 1\nCOUNT 1 1 1\n"},        // COUNT repeated
           {"SIZE 4 4 4\nTYPE F F F\n", "TYPE F F F\nSIZE 4 4 4\n"}, // TYPE before SIZE
           {"POINTS 2\n", ""}})                                      // (POINTS moved before COUNT below)
  {
    std::string header = kHeader;
    header.replace (header.find (edit.first), edit.first.size (), edit.second);
    if (edit.second.empty ())
      header.replace (header.find ("COUNT"), 0, "POINTS 2\n");
    bad.push_back (writeTemp ("order" + std::to_string (bad.size ()) + ".pcd", header + body));
  }
  std::string width_first = kHeader;
  width_first.erase (width_first.find ("WIDTH 2\n"), 8);
  width_first.replace (width_first.find ("SIZE"), 0, "WIDTH 2\n");
  bad.push_back (writeTemp ("width_first.pcd", width_first + body));
  for (const std::string &path : bad)
  {
    EXPECT_FALSE (validatePCDFile (path, error)) << path;
    EXPECT_NE (error.find ("repeated or out of order"), std::string::npos) << path << ": " << error;
    std::remove (path.c_str ());
  }
  for (const char *reproducer : {"/fuzz/corpus/fuzz_pcd_cloud/crash-size-after-type.pcd",
                                 "/fuzz/corpus/fuzz_pcd_cloud/crash-points-before-count.pcd"})
    EXPECT_FALSE (validatePCDFile (PCL_SQ_SOURCE_DIR + std::string (reproducer), error)) << reproducer;
  // The optional lines (VERSION, COUNT, HEIGHT, VIEWPOINT) may be left out, and comments go anywhere.
  const std::string minimal = writeTemp ("minimal.pcd", "# c\nFIELDS x y z\n# c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\n"
                                                        "POINTS 2\n" + body);
  EXPECT_TRUE (validatePCDFile (minimal, error)) << error;
  std::remove (minimal.c_str ());
}

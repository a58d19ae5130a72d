/*
 * Superquadric PCD files: round trips, validation of bad files, atomic writes.
 */
#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

using namespace pcl::superquadric;

namespace
{
std::string
tempPath (const std::string &name)
{
  return ::testing::TempDir () + "pcl_sq_io_" + std::to_string (::getpid ()) + "_" + name;
}

std::string
readAll (const std::string &path)
{
  std::ifstream in (path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf ();
  return s.str ();
}

std::vector<SuperquadricPart>
sampleParts ()
{
  SuperquadricPart a;
  a.model = Superquadric (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, Eigen::Vector3d (1, 2, 3),
                          rotationFromEulerZYZ (0.3, 0.8, -1.1));
  a.label = 4;
  a.support = 1234;
  a.fit_error = 0.01f;
  SuperquadricPart b = a;
  b.label = 9;
  b.type = PartModelType::PLANE;
  b.model = Superquadric (Eigen::Vector3d (2.0, 3.0, 0.0), 0.0, 0.0, Eigen::Vector3d (0, 0, -1));
  return {a, b};
}
} // namespace

TEST (SuperquadricIO, RoundTrip)
{
  const std::string path = tempPath ("round.pcd");
  std::string error;
  ASSERT_TRUE (saveSuperquadricPCD (path, sampleParts (), error)) << error;
  std::vector<SuperquadricPart> back;
  ASSERT_TRUE (loadSuperquadricPCD (path, back, error)) << error;
  ASSERT_EQ (back.size (), 2u);
  EXPECT_EQ (back[0].label, 4u);
  EXPECT_EQ (back[0].support, 1234u);
  EXPECT_EQ (back[1].type, PartModelType::PLANE);
  EXPECT_TRUE (back[0].model.getRotation ().isApprox (sampleParts ()[0].model.getRotation (), 1e-6));
  EXPECT_TRUE (back[0].model.getSize ().isApprox (Eigen::Vector3d (1.0, 0.6, 1.5), 1e-6));
  // It is an ordinary PCD for PCL: x y z are the centres.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  ASSERT_EQ (pcl::io::loadPCDFile (path, xyz), 0);
  EXPECT_FLOAT_EQ (xyz[0].z, 3.0f);
  std::remove (path.c_str ());
}

TEST (SuperquadricIO, EmptySetRoundTrips)
{
  const std::string path = tempPath ("empty.pcd");
  std::string error;
  ASSERT_TRUE (saveSuperquadricPCD (path, {}, error)) << error;
  std::vector<SuperquadricPart> back (3);
  ASSERT_TRUE (loadSuperquadricPCD (path, back, error)) << error;
  EXPECT_TRUE (back.empty ());
  std::remove (path.c_str ());
}

TEST (SuperquadricIO, RejectsNonFiniteAndOutOfRangeValues)
{
  for (int which = 0; which < 3; ++which)
  {
    pcl::PointCloud<pcl::PointSuperquadric> cloud = toCloud (sampleParts ());
    if (which == 0)
      cloud[0].a2 = std::numeric_limits<float>::quiet_NaN ();
    else if (which == 1)
      cloud[0].e1 = -0.5f;
    else
      cloud[0].phi = std::numeric_limits<float>::infinity ();
    const std::string path = tempPath ("bad" + std::to_string (which) + ".pcd");
    ASSERT_EQ (pcl::io::savePCDFileASCII (path, cloud), 0);
    std::vector<SuperquadricPart> parts;
    std::string error;
    EXPECT_FALSE (loadSuperquadricPCD (path, parts, error));
    EXPECT_NE (error.find ("part 0"), std::string::npos) << error;
    EXPECT_TRUE (parts.empty ());
    std::remove (path.c_str ());
  }
}

TEST (SuperquadricIO, RejectsPlainCloudsAndMalformedFiles)
{
  std::string error;
  std::vector<SuperquadricPart> parts;
  const std::string plain = tempPath ("plain.pcd");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back (pcl::PointXYZ (1, 2, 3));
  ASSERT_EQ (pcl::io::savePCDFileBinary (plain, xyz), 0);
  EXPECT_FALSE (loadSuperquadricPCD (plain, parts, error));
  EXPECT_NE (error.find ("missing"), std::string::npos) << error;

  const std::string garbage = tempPath ("garbage.pcd");
  std::ofstream (garbage) << "this is not a point cloud\n\x01\x02";
  EXPECT_FALSE (loadSuperquadricPCD (garbage, parts, error));

  // A binary superquadric file cut in the middle of its data.
  const std::string full = tempPath ("full.pcd"), cut = tempPath ("cut.pcd");
  ASSERT_TRUE (saveSuperquadricPCD (full, sampleParts (), error));
  pcl::PointCloud<pcl::PointSuperquadric> big = toCloud (std::vector<SuperquadricPart> (50, sampleParts ()[0]));
  ASSERT_EQ (pcl::io::savePCDFileBinary (full, big), 0);
  const std::string bytes = readAll (full);
  std::ofstream (cut, std::ios::binary) << bytes.substr (0, bytes.size () / 2);
  EXPECT_FALSE (loadSuperquadricPCD (cut, parts, error));
  EXPECT_FALSE (loadSuperquadricPCD (tempPath ("does_not_exist.pcd"), parts, error));
  for (const std::string &p : {plain, garbage, full, cut})
    std::remove (p.c_str ());
}

TEST (AtomicFile, FailedWriteLeavesExistingFileUntouched)
{
  const std::string path = tempPath ("keep.txt");
  std::ofstream (path) << "precious";
  std::string error;
  EXPECT_FALSE (writeFileAtomically (
      path,
      [] (const std::string &tmp) {
        std::ofstream (tmp) << "half";
        return false;
      },
      error));
  EXPECT_EQ (readAll (path), "precious");
  EXPECT_FALSE (std::ifstream (path + ".tmp." + std::to_string (::getpid ())).good ());
  EXPECT_TRUE (writeFileAtomically (path, [] (const std::string &tmp) { return !!(std::ofstream (tmp) << "new"); }, error));
  EXPECT_EQ (readAll (path), "new");
  std::remove (path.c_str ());
}

TEST (AtomicFile, TextFileIsWrittenWholeOrNotAtAll)
{
  const std::string path = tempPath ("text.json");
  std::string error;
  ASSERT_TRUE (writeTextFileAtomically (path, "{\"a\": 1}\n", error)) << error;
  EXPECT_EQ (readAll (path), "{\"a\": 1}\n");
  // A destination in a folder that does not exist: an error, nothing written.
  const std::string bad = tempPath ("no_such_dir/x.json");
  EXPECT_FALSE (writeTextFileAtomically (bad, "x", error));
  EXPECT_FALSE (error.empty ());
  EXPECT_FALSE (std::ifstream (bad).good ());
}

namespace
{
/** A new empty folder for one AtomicFileSet test. */
std::string
freshDir (const std::string &name)
{
  const std::string dir = tempPath (name);
  std::filesystem::remove_all (dir);
  std::filesystem::create_directories (dir);
  return dir + "/";
}

/** The names in \a dir. */
std::set<std::string>
listDir (const std::string &dir)
{
  std::set<std::string> names;
  for (const auto &entry : std::filesystem::directory_iterator (dir))
    names.insert (entry.path ().filename ().string ());
  return names;
}
} // namespace

TEST (AtomicFileSet, CommitReplacesEveryOutputAndLeavesNoTemporaries)
{
  const std::string dir = freshDir ("set_ok");
  std::ofstream (dir + "a.pcd") << "old a";
  AtomicFileSet set;
  const std::string a = set.add (dir + "a.pcd");
  const std::string b = set.add (dir + "b.json");
  EXPECT_EQ (a.substr (a.size () - 4), ".pcd"); // tools select files by extension
  std::ofstream (a) << "new a";
  std::ofstream (b) << "new b";
  std::string error;
  ASSERT_TRUE (set.commit (error)) << error;
  EXPECT_EQ (readAll (dir + "a.pcd"), "new a");
  EXPECT_EQ (readAll (dir + "b.json"), "new b");
  EXPECT_EQ (listDir (dir), (std::set<std::string> {"a.pcd", "b.json"}));
  std::filesystem::remove_all (dir);
}

TEST (AtomicFileSet, DirectoryAsSecondOutputChangesNothing)
{
  const std::string dir = freshDir ("set_dir");
  std::ofstream (dir + "a.pcd") << "old a";
  std::filesystem::create_directory (dir + "b.pcd");
  AtomicFileSet set;
  std::ofstream (set.add (dir + "a.pcd")) << "new a";
  std::ofstream (set.add (dir + "b.pcd")) << "new b";
  std::string error;
  EXPECT_FALSE (set.commit (error));
  EXPECT_NE (error.find ("directory"), std::string::npos) << error;
  EXPECT_EQ (readAll (dir + "a.pcd"), "old a");
  EXPECT_EQ (listDir (dir), (std::set<std::string> {"a.pcd", "b.pcd"}));
  std::filesystem::remove_all (dir);
}

TEST (AtomicFileSet, FailedRenameMidwayRestoresTheOutputsReplacedBefore)
{
  const std::string dir = freshDir ("set_rollback");
  std::ofstream (dir + "b.pcd") << "old b";
  AtomicFileSet set;
  std::ofstream (set.add (dir + "a.pcd")) << "new a"; // did not exist: must be removed again
  std::ofstream (set.add (dir + "b.pcd")) << "new b"; // existed: must get its old content back
  set.add (dir + "c.pcd");                            // its temporary is never written: renaming it fails
  std::string error;
  EXPECT_FALSE (set.commit (error));
  EXPECT_NE (error.find ("c.pcd"), std::string::npos) << error;
  EXPECT_EQ (readAll (dir + "b.pcd"), "old b");
  EXPECT_EQ (listDir (dir), (std::set<std::string> {"b.pcd"}));
  std::filesystem::remove_all (dir);
}

TEST (AtomicFileSet, UncommittedSetRemovesItsTemporaries)
{
  const std::string dir = freshDir ("set_discard");
  std::ofstream (dir + "a.pcd") << "old a";
  {
    AtomicFileSet set;
    std::ofstream (set.add (dir + "a.pcd")) << "new a";
    std::ofstream (set.add (dir + "b.pcd")) << "new b";
  }
  EXPECT_EQ (readAll (dir + "a.pcd"), "old a");
  EXPECT_EQ (listDir (dir), (std::set<std::string> {"a.pcd"}));
  std::filesystem::remove_all (dir);
}

TEST (AtomicFile, RefusesInvalidSuperquadric)
{
  const std::string path = tempPath ("invalid.pcd");
  std::vector<SuperquadricPart> parts = sampleParts ();
  parts[0].model.setSize (Eigen::Vector3d (1.0, std::numeric_limits<double>::quiet_NaN (), 1.0));
  std::string error;
  EXPECT_FALSE (saveSuperquadricPCD (path, parts, error));
  EXPECT_FALSE (std::ifstream (path).good ());
}

// An empty set whose fields do not map one to one (a3 stored as double) made PCL 1.13's fromPCLPointCloud2 index
// element 0 of the empty cloud (undefined behaviour; fuzz_superquadric_pcd under UBSan).
TEST (SuperquadricIO, EmptySetWithOddFieldsLoadsWithoutConversion)
{
  std::vector<SuperquadricPart> parts (2);
  std::string error;
  EXPECT_TRUE (loadSuperquadricPCD (
      PCL_SQ_SOURCE_DIR "/fuzz/corpus/fuzz_superquadric_pcd/crash-empty-set-with-double-field.pcd", parts, error))
      << error;
  EXPECT_TRUE (parts.empty ());
}

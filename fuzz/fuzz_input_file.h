/*
 * Fuzz helper: the parsers that read files (PCD readers) get the fuzzer's bytes through a temporary file.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace pcl_sq_fuzz
{
/** PCL prints every parse error; a fuzzer runs millions of inputs, so keep it quiet (idempotent). */
void
silencePCL ();

/** A temporary file holding the given bytes, removed when it goes out of scope (and PCL silenced). One per
  * process and call; the name carries the pid so that parallel fuzzing jobs (-jobs=N) do not collide. */
class InputFile
{
public:
  InputFile (const std::uint8_t *data, std::size_t size, const char *suffix = ".pcd")
  {
    silencePCL ();
    const char *dir = std::getenv ("TMPDIR");
    path_ = std::string (dir && *dir ? dir : "/tmp") + "/pcl_sq_fuzz_" + std::to_string (::getpid ()) + suffix;
    if (std::FILE *f = std::fopen (path_.c_str (), "wb"))
    {
      ok_ = size == 0 || std::fwrite (data, 1, size, f) == size;
      ok_ = (std::fclose (f) == 0) && ok_;
    }
  }
  ~InputFile () { std::remove (path_.c_str ()); }
  InputFile (const InputFile &) = delete;
  InputFile &operator= (const InputFile &) = delete;

  const std::string &path () const { return path_; }
  bool ok () const { return ok_; }

private:
  std::string path_;
  bool ok_ {false};
};
} // namespace pcl_sq_fuzz

// Tests of lib/safe_output.h: atomic files and staged directories.
#include "lib/safe_output.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "lib/errors.h"

namespace fs = std::filesystem;
using bearing_cert::InputError;
using bearing_cert::StagedDirectory;
using bearing_cert::WriteFileAtomic;

namespace {

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Scratch {
  fs::path dir;
  Scratch() {
    char tmpl[] = "/tmp/bc_safe_output_XXXXXX";
    dir = mkdtemp(tmpl);
  }
  ~Scratch() { fs::remove_all(dir); }
};

size_t Entries(const fs::path& dir) {
  size_t k = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++k;
  return k;
}

}  // namespace

TEST_CASE("WriteFileAtomic writes, replaces, and refuses the input file", "[lib][safe_output]") {
  Scratch s;
  const fs::path f = s.dir / "out.csv";
  WriteFileAtomic(f.string(), "a,b\n");
  CHECK(Read(f) == "a,b\n");
  WriteFileAtomic(f.string(), "c\n");
  CHECK(Read(f) == "c\n");
  CHECK(Entries(s.dir) == 1);  // no temporary left behind
  // The input file, also under another name (hard link), is never overwritten.
  const fs::path link = s.dir / "alias.csv";
  fs::create_hard_link(f, link);
  CHECK_THROWS_AS(WriteFileAtomic(link.string(), "x", {f.string()}), InputError);
  CHECK(Read(f) == "c\n");
  CHECK_THROWS_AS(WriteFileAtomic(s.dir.string(), "x"), InputError);  // a directory
  CHECK_THROWS_AS(WriteFileAtomic((s.dir / "missing" / "f").string(), "x"), InputError);
}

TEST_CASE("StagedDirectory commits atomically and leaves nothing on failure", "[lib][safe_output]") {
  Scratch s;
  const fs::path out = s.dir / "report";
  {
    StagedDirectory d(out.string(), false);
    std::ofstream(d.File("a.txt")) << "1";
    CHECK(!fs::exists(out));  // nothing visible before Commit
    d.Commit();
  }
  CHECK(Read(out / "a.txt") == "1");
  // Existing directory: refused without force, untouched.
  CHECK_THROWS_AS(StagedDirectory(out.string(), false), InputError);
  CHECK(Read(out / "a.txt") == "1");
  // An interrupted run (no Commit: exception) leaves the old report and no staging directory.
  try {
    StagedDirectory d(out.string(), true);
    std::ofstream(d.File("b.txt")) << "2";
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  CHECK(Read(out / "a.txt") == "1");
  CHECK(!fs::exists(out / "b.txt"));
  CHECK(Entries(s.dir) == 1);
  // Forced replacement.
  {
    StagedDirectory d(out.string(), true);
    std::ofstream(d.File("b.txt")) << "2";
    d.Commit();
  }
  CHECK(!fs::exists(out / "a.txt"));
  CHECK(Read(out / "b.txt") == "2");
  CHECK(Entries(s.dir) == 1);
}

TEST_CASE("StagedDirectory refuses to hold or replace the input file", "[lib][safe_output]") {
  Scratch s;
  const fs::path in = s.dir / "formation.json";
  std::ofstream(in) << "{}";
  CHECK_THROWS_AS(StagedDirectory(s.dir.string(), true, {in.string()}), InputError);
  CHECK_THROWS_AS(StagedDirectory(in.string(), true, {in.string()}), InputError);
  CHECK_THROWS_AS(StagedDirectory((s.dir / "no" / "such" / "parent").string(), false), InputError);
  CHECK(fs::exists(in));
}

// Tests of lib/safe_output.h: atomic files and staged directories.
#include "lib/safe_output.h"

#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "lib/errors.h"

namespace fs = std::filesystem;
using bearing_cert::InputError;
using bearing_cert::kOutputStamp;
using bearing_cert::StagedDirectory;
using bearing_cert::WriteFileAtomic;
using Catch::Matchers::Contains;

namespace {

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory under the system temporary directory, removed at scope exit.
struct Scratch {
  fs::path dir;
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "bc_safe_output_XXXXXX").string();
    REQUIRE(mkdtemp(tmpl.data()) != nullptr);
    dir = fs::canonical(tmpl);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// Changes the working directory for one test; restores it at scope exit.
struct InDirectory {
  fs::path saved = fs::current_path();
  explicit InDirectory(const fs::path& dir) { fs::current_path(dir); }
  ~InDirectory() {
    std::error_code ec;
    fs::current_path(saved, ec);
  }
};

// Sets $HOME for one test; restores (or unsets) it at scope exit.
struct HomeIs {
  bool had;
  std::string saved;
  explicit HomeIs(const fs::path& home) {
    const char* h = std::getenv("HOME");
    had = h != nullptr;
    if (had) saved = h;
    ::setenv("HOME", home.c_str(), 1);
  }
  ~HomeIs() {
    if (had)
      ::setenv("HOME", saved.c_str(), 1);
    else
      ::unsetenv("HOME");
  }
};

// A directory written by bearing-cert: built by StagedDirectory, one file in it.
void Written(const fs::path& dir, const std::string& file = "old.txt", const std::string& text = "old") {
  StagedDirectory d(dir.string(), false);
  std::ofstream(d.File(file)) << text;
  d.Commit();
}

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

TEST_CASE("WriteFileAtomically: the overwrite and refusal rules are parameters", "[lib][safe_output]") {
  using bearing_cert::WriteFileAtomically;
  using bearing_cert::WriteRules;
  Scratch s;
  const fs::path f = s.dir / "data.csv";
  WriteRules mine;
  mine.context = "--out D: ";
  mine.replaceable = [](const std::string& path) { return Read(path).rfind("ours,", 0) == 0; };
  // A new file is written; one it recognises as its own is replaced.
  WriteFileAtomically(f.string(), "ours,1\n", mine);
  CHECK(Read(f) == "ours,1\n");
  WriteFileAtomically(f.string(), "ours,2\n", mine);
  CHECK(Read(f) == "ours,2\n");
  // A foreign file is refused and kept, with the context and the path in one line.
  std::ofstream(f) << "theirs\n";
  CHECK_THROWS_WITH(WriteFileAtomically(f.string(), "ours,3\n", mine),
                    Contains("--out D: " + f.string() + ": exists and was not written by bearing-cert"));
  CHECK(Read(f) == "theirs\n");
  // Without the rule any existing file is replaced (a staging directory's own files).
  WriteFileAtomically(f.string(), "ours,4\n");
  CHECK(Read(f) == "ours,4\n");
  // A symbolic link is not a regular file: refused under the rule, its target untouched.
  const fs::path link = s.dir / "link.csv";
  fs::create_symlink(f, link);
  CHECK_THROWS_WITH(WriteFileAtomically(link.string(), "ours,5\n", mine), Contains("is not a regular file"));
  CHECK(Read(f) == "ours,4\n");
  // The input file, under any name, is refused before the replaceable rule is asked.
  WriteRules input = mine;
  input.inputs = {f.string()};
  CHECK_THROWS_WITH(WriteFileAtomically(f.string(), "ours,6\n", input),
                    Contains("refusing to overwrite the input file"));
  CHECK(Read(f) == "ours,4\n");
  CHECK(Entries(s.dir) == 2);  // data.csv and link.csv: no temporary left behind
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

TEST_CASE("StagedDirectory stamps what it writes; --force replaces a stamped directory", "[lib][safe_output]") {
  Scratch s;
  const fs::path out = s.dir / "report";
  Written(out);
  CHECK(fs::is_regular_file(fs::symlink_status(out / kOutputStamp)));
  CHECK(Read(out / kOutputStamp) == "bearing-cert\n");
  CHECK(bearing_cert::IsStampedOutput(out.string()));
  {
    StagedDirectory d(out.string(), true, {}, "report");
    // The stamp is in the staging directory before Commit.
    CHECK(Read(fs::path(d.path()) / kOutputStamp) == "bearing-cert report\n");
    std::ofstream(d.File("new.txt")) << "new";
    d.Commit();
  }
  CHECK(Read(out / "new.txt") == "new");
  CHECK(!fs::exists(out / "old.txt"));
  CHECK(Read(out / kOutputStamp) == "bearing-cert report\n");
  CHECK(Entries(s.dir) == 1);  // nothing aside, no staging left
}

TEST_CASE("--force refuses a directory bearing-cert did not write", "[lib][safe_output]") {
  Scratch s;
  const fs::path out = s.dir / "thesis";
  fs::create_directories(out / "docs");
  std::ofstream(out / "docs" / "thesis.tex") << "\\documentclass{book}\n";
  CHECK_THROWS_WITH(StagedDirectory(out.string(), true),
                    Contains(out.string() + ": was not written by bearing-cert") && Contains(kOutputStamp));
  CHECK(Read(out / "docs" / "thesis.tex") == "\\documentclass{book}\n");
  CHECK(Entries(out) == 1);
  CHECK(Entries(s.dir) == 1);  // no staging directory created
  SECTION("a stamp that is a symbolic link does not count") {
    std::ofstream(s.dir / "elsewhere") << "bearing-cert report\n";
    fs::create_symlink(s.dir / "elsewhere", out / kOutputStamp);
    CHECK_THROWS_WITH(StagedDirectory(out.string(), true), Contains("was not written by bearing-cert"));
  }
  SECTION("nor one that is a directory") {
    fs::create_directory(out / kOutputStamp);
    CHECK_THROWS_WITH(StagedDirectory(out.string(), true), Contains("was not written by bearing-cert"));
  }
  CHECK(Read(out / "docs" / "thesis.tex") == "\\documentclass{book}\n");
}

TEST_CASE("--force never replaces the current directory, even stamped", "[lib][safe_output]") {
  Scratch s;
  const fs::path work = s.dir / "work";
  Written(work);
  for (const char* sibling : {"alpha", "beta"}) {
    fs::create_directory(work / sibling);
    std::ofstream(work / sibling / "data.txt") << sibling;
  }
  {
    InDirectory cd(work);
    CHECK_THROWS_WITH(StagedDirectory(work.string(), true), Contains(work.string() + ": is the current directory"));
    CHECK_THROWS_WITH(StagedDirectory(work.string() + "/", true), Contains("is the current directory"));
    CHECK_THROWS_WITH(StagedDirectory(".", true), Contains("is the current directory"));
  }
  for (const char* sibling : {"alpha", "beta"}) CHECK(Read(work / sibling / "data.txt") == sibling);
  CHECK(Read(work / "old.txt") == "old");
  CHECK(Entries(work) == 4);  // old.txt, the stamp, alpha, beta
  CHECK(Entries(s.dir) == 1);
}

TEST_CASE("--force never replaces an ancestor of the current directory", "[lib][safe_output]") {
  Scratch s;
  const fs::path top = s.dir / "top";
  Written(top);
  fs::create_directories(top / "sub" / "deeper");
  {
    InDirectory cd(top / "sub" / "deeper");
    CHECK_THROWS_WITH(StagedDirectory(top.string(), true),
                      Contains(top.string() + ": is an ancestor of the current directory"));
    CHECK_THROWS_WITH(StagedDirectory("../..", true), Contains("is an ancestor of the current directory"));
  }
  CHECK(fs::is_directory(top / "sub" / "deeper"));
  CHECK(Read(top / "old.txt") == "old");
}

TEST_CASE("--force never replaces $HOME or an ancestor of it", "[lib][safe_output]") {
  Scratch s;
  const fs::path home = s.dir / "home";
  Written(home, "notes.txt", "mine");
  {
    HomeIs h(home);
    CHECK_THROWS_WITH(StagedDirectory(home.string(), true), Contains(home.string() + ": is the home directory"));
  }
  const fs::path parent = s.dir / "users";
  Written(parent);
  fs::create_directories(parent / "me");
  {
    HomeIs h(parent / "me");
    CHECK_THROWS_WITH(StagedDirectory(parent.string(), true),
                      Contains(parent.string() + ": is an ancestor of the home directory"));
  }
  CHECK(Read(home / "notes.txt") == "mine");
  CHECK(fs::is_directory(parent / "me"));
}

TEST_CASE("--force never replaces the filesystem root", "[lib][safe_output]") {
  CHECK_THROWS_WITH(StagedDirectory("/", true), Contains("/: is the filesystem root"));
  CHECK_THROWS_WITH(StagedDirectory("//", true), Contains("is the filesystem root"));
}

TEST_CASE("--force refuses a stamped directory holding an input file at any depth", "[lib][safe_output]") {
  Scratch s;
  const fs::path out = s.dir / "report";
  Written(out);
  fs::create_directories(out / "a" / "b");
  const fs::path in = out / "a" / "b" / "formation.json";
  std::ofstream(in) << "{}";
  CHECK_THROWS_WITH(StagedDirectory(out.string(), true, {in.string()}),
                    Contains(out.string() + ": refusing to write over the input file"));
  // Named through a relative path as well.
  {
    InDirectory cd(s.dir);
    CHECK_THROWS_AS(StagedDirectory("report", true, {"report/a/./b/formation.json"}), InputError);
  }
  CHECK(Read(in) == "{}");
  CHECK(Entries(s.dir) == 1);
}

TEST_CASE("--force refuses a symbolic link, even to a stamped directory", "[lib][safe_output]") {
  Scratch s;
  const fs::path real = s.dir / "real";
  Written(real);
  const fs::path link = s.dir / "link";
  fs::create_directory_symlink(real, link);
  CHECK_THROWS_WITH(StagedDirectory(link.string(), true), Contains(link.string() + ": is a symbolic link"));
  CHECK_THROWS_WITH(StagedDirectory(link.string() + "/", true), Contains("is a symbolic link"));
  CHECK_THROWS_WITH(StagedDirectory(link.string(), false), Contains("is a symbolic link"));
  CHECK(fs::is_symlink(link));
  CHECK(Read(real / "old.txt") == "old");
  CHECK(Entries(s.dir) == 2);
  // A dangling link is refused too (a rename would replace the link itself).
  const fs::path dangling = s.dir / "dangling";
  fs::create_directory_symlink(s.dir / "nowhere", dangling);
  CHECK_THROWS_WITH(StagedDirectory(dangling.string(), true), Contains("is a symbolic link"));
}

TEST_CASE("Without --force an existing directory is refused, stamped or not", "[lib][safe_output]") {
  Scratch s;
  const fs::path stamped = s.dir / "stamped", plain = s.dir / "plain";
  Written(stamped);
  fs::create_directory(plain);
  std::ofstream(plain / "keep.txt") << "keep";
  CHECK_THROWS_WITH(StagedDirectory(stamped.string(), false),
                    Contains(stamped.string() + ": already exists: pass --force"));
  CHECK_THROWS_WITH(StagedDirectory(plain.string(), false),
                    Contains(plain.string() + ": already exists: pass --force"));
  CHECK(Read(stamped / "old.txt") == "old");
  CHECK(Read(plain / "keep.txt") == "keep");
  CHECK(Entries(s.dir) == 2);
}

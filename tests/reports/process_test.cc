// Tests of reports/internal/process.h: running a program without a shell.
#include "reports/internal/process.h"

#include <string>

#include <catch2/catch.hpp>

using bearing_cert::internal::FindExecutable;
using bearing_cert::internal::RunProcess;
using Catch::Matchers::Contains;

TEST_CASE("FindExecutable names an executable file, on PATH or as given", "[reports][process]") {
  const std::string sh = FindExecutable("sh");
  REQUIRE(!sh.empty());
  CHECK(sh.size() > 3);
  CHECK(sh.compare(sh.size() - 3, 3, "/sh") == 0);
  CHECK(FindExecutable("/bin/sh") == "/bin/sh");
  CHECK(FindExecutable("bc-no-such-program-7f3a").empty());
  CHECK(FindExecutable("/etc/passwd").empty());  // exists, not executable
  CHECK(FindExecutable("/").empty());            // a directory
  CHECK(FindExecutable("").empty());
}

TEST_CASE("RunProcess captures stdout and stderr and the exit status", "[reports][process]") {
  const auto r = RunProcess({"sh", "-c", "echo out; echo err >&2; exit 3"});
  CHECK(r.started);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.output, Contains("out\n") && Contains("err\n"));
  const auto ok = RunProcess({FindExecutable("sh"), "-c", "printf 'a b'"});
  CHECK(ok.started);
  CHECK(ok.exit_code == 0);
  CHECK(ok.output == "a b");  // arguments are passed as they are, no shell splitting
}

TEST_CASE("RunProcess: stdin is /dev/null, cwd is honoured, signals are 128 + n", "[reports][process]") {
  const auto cat = RunProcess({"cat"});
  CHECK(cat.started);
  CHECK(cat.exit_code == 0);
  CHECK(cat.output.empty());
  const auto pwd = RunProcess({"sh", "-c", "pwd -P"}, "/");
  CHECK(pwd.output == "/\n");
  const auto killed = RunProcess({"sh", "-c", "kill -9 $$"});
  CHECK(killed.started);
  CHECK(killed.exit_code == 128 + 9);
  // A child that exits 127 itself did start (only a failed spawn is "not started").
  const auto own127 = RunProcess({"sh", "-c", "exit 127"});
  CHECK(own127.started);
  CHECK(own127.exit_code == 127);
}

TEST_CASE("RunProcess says why a program could not be started", "[reports][process]") {
  const auto missing = RunProcess({"/nonexistent/bc-gnuplot"});
  CHECK_FALSE(missing.started);
  CHECK_THAT(missing.output, Contains("cannot execute /nonexistent/bc-gnuplot") && Contains("No such file"));
  const auto not_on_path = RunProcess({"bc-no-such-program-7f3a"});
  CHECK_FALSE(not_on_path.started);
  CHECK_THAT(not_on_path.output, Contains("cannot execute bc-no-such-program-7f3a"));
  const auto no_dir = RunProcess({"sh", "-c", "true"}, "/nonexistent/bc-dir");
  CHECK_FALSE(no_dir.started);
  CHECK_THAT(no_dir.output, Contains("cannot enter directory /nonexistent/bc-dir"));
  CHECK_FALSE(RunProcess({}).started);
}

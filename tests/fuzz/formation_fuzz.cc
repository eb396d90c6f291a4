// libFuzzer target for the formation-file parser. Any input must either parse
// or throw InputError; a parsed formation must round-trip through
// FormationToJson. Anything else (crash, other exception, sanitizer report)
// is a bug: keep the input as a test in tests/bad_inputs/.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lib/errors.h"
#include "lib/formation_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bearing_cert::Formation f;
  try {
    f = bearing_cert::ParseFormation(text, "fuzz");
  } catch (const bearing_cert::InputError&) {
    return 0;
  }
  const std::string again = bearing_cert::FormationToJson(f);
  bearing_cert::Formation g;
  try {
    g = bearing_cert::ParseFormation(again, "roundtrip");
  } catch (const bearing_cert::InputError&) {
    std::abort();  // what we write we must be able to read
  }
  if (g.target != f.target || g.m() != f.m() || g.leaders != f.leaders || g.d != f.d) std::abort();
  return 0;
}

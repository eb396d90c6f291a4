// The YAML family of the soundness harness (issue 21): a hostile formation
// (GenHostileCase) as its JSON document, written again as YAML in several
// styles (block mappings, flow collections, both mixed; comments; plain,
// single- and double-quoted keys and names; LF, CRLF or lone-CR line breaks;
// integers in decimal, 0x.. or 0o.. where the value is an integer, however
// wide; floats in the YAML 1.2 core-schema forms .5, 5., +1E3, -.0). Both
// texts are parsed; the Formations must be the same bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <rapidcheck.h>

#include "lib/errors.h"
#include "lib/formation_io.h"
#include "tests/support/soundness.h"

namespace bc_test {

struct YamlCase {
  std::string json;  ///< the formation's JSON document
  std::string yaml;  ///< the same data written as YAML
  std::string kind;
};

inline void showValue(const YamlCase& c, std::ostream& os) {
  std::string shown;  // line breaks visible
  for (char ch : c.yaml) shown += ch == '\r' ? std::string("\\r") : std::string(1, ch);
  os << "kind " << c.kind << "\nYAML:\n" << shown << "\nJSON:\n" << c.json;
}

namespace yaml_internal {

// The exact integer value of a finite integer-valued double |x| in base 16 or 8.
inline std::string IntegerDigits(double x, int base) {
  int e = 0;
  const double m = std::frexp(std::fabs(x), &e);  // |x| = m 2^e, 0.5 <= m < 1
  auto mant = static_cast<uint64_t>(std::ldexp(m, 53));
  e -= 53;
  while (e < 0) {  // integer-valued: the low bits are zero
    mant >>= 1;
    ++e;
  }
  std::string bits;  // binary, most significant first
  for (uint64_t v = mant; v; v >>= 1) bits.insert(bits.begin(), static_cast<char>('0' + (v & 1)));
  if (bits.empty()) bits = "0";
  bits += std::string(static_cast<size_t>(e), '0');
  const int w = base == 16 ? 4 : 3;
  bits.insert(0, (w - bits.size() % w) % w, '0');
  std::string out;
  for (size_t k = 0; k < bits.size(); k += w) {
    int d = 0;
    for (int b = 0; b < w; ++b) d = 2 * d + (bits[k + b] - '0');
    out += "0123456789abcdef"[d];
  }
  return out;
}

// A number as YAML 1.2 core-schema text for the same double (or integer).
inline std::string Number(const nlohmann::json& v) {
  if (v.is_number_unsigned() || v.is_number_integer()) {
    const long long i = v.get<long long>();
    if (i >= 0 && *rc::gen::arbitrary<bool>()) {
      const bool hex = *rc::gen::arbitrary<bool>();
      return (hex ? "0x" : "0o") + IntegerDigits(static_cast<double>(i), hex ? 16 : 8);
    }
    return (i >= 0 && *rc::gen::arbitrary<bool>() ? "+" : "") + std::to_string(i);
  }
  const double x = v.get<double>();
  if (x == 0) return std::signbit(x) ? *rc::gen::element<std::string>("-0.0", "-.0", "-0e0") : "0.0";
  if (std::floor(x) == x && x > 0 && *Uni(0, 3) == 0) {  // an integer: exact in hex or octal, however wide
    const bool hex = *rc::gen::arbitrary<bool>();
    return (hex ? "0x" : "0o") + IntegerDigits(x, hex ? 16 : 8);
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += *rc::gen::element<std::string>(".", ".0", "e0");
  switch (*Uni(0, 4)) {
    case 0:  // 0.5 -> .5, -0.5 -> -.5
      if (s.compare(0, 2, "0.") == 0) s.erase(0, 1);
      if (s.compare(0, 3, "-0.") == 0) s.erase(1, 1);
      break;
    case 1:
      for (char& ch : s)
        if (ch == 'e') ch = 'E';
      break;
    case 2:
      if (x > 0) s = "+" + s;
      break;
    default: break;
  }
  return s;
}

inline std::string Key(const std::string& k) {
  switch (*Uni(0, 3)) {
    case 0: return "\"" + k + "\"";
    case 1: return "'" + k + "'";
    default: return k;
  }
}

inline std::string Scalar(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>() == "hostile" ? Key("hostile") : v.dump();
  return Number(v);
}

// Flow style; line breaks (with comments) between elements sometimes.
inline std::string Flow(const nlohmann::json& v, bool comments) {
  if (!v.is_structured()) return Scalar(v);
  const bool map = v.is_object();
  std::string s = map ? "{" : "[";
  size_t k = 0;
  for (auto it = v.begin(); it != v.end(); ++it, ++k) {
    if (k) s += ",";
    if (*Uni(0, 6) == 0)
      s += comments && *rc::gen::arbitrary<bool>() ? "  # [a, {b: 'c\n  " : "\n  ";
    else if (k)
      s += " ";
    if (map) s += Key(it.key()) + ": ";
    s += Flow(it.value(), comments);
  }
  return s + (map ? "}" : "]");
}

inline void Block(const nlohmann::json& v, int indent, bool comments, std::string* out) {
  const std::string pad(static_cast<size_t>(indent), ' ');
  auto entry = [&](const std::string& head, const nlohmann::json& x) {
    const bool flat = !x.is_structured() || x.empty() || *Uni(0, 3) > 0;
    const bool rows = x.is_array() && !x.empty() && x[0].is_array();
    if (flat && !(rows && *rc::gen::arbitrary<bool>())) {
      *out += pad + head + " " + Flow(x, comments) + (comments && *Uni(0, 4) == 0 ? "  # ' \" [ {" : "") + "\n";
    } else {
      *out += pad + head + (comments && *Uni(0, 3) == 0 ? "  # a comment" : "") + "\n";
      Block(x, indent + 2, comments, out);
    }
  };
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (comments && *Uni(0, 4) == 0) *out += pad + "# " + it.key() + ":\n";
      entry(Key(it.key()) + ":", it.value());
    }
  } else {
    for (const auto& x : v) entry("-", x);
  }
}

}  // namespace yaml_internal

/// A hostile formation's JSON document and the same data as YAML.
inline rc::Gen<YamlCase> GenYamlCase() {
  return rc::gen::exec([] {
    using namespace yaml_internal;
    const HostileCase hc = *GenHostileCase();
    YamlCase c;
    c.json = bearing_cert::FormationToJson(hc.f);
    const nlohmann::json doc = nlohmann::json::parse(c.json);
    const bool comments = *rc::gen::arbitrary<bool>();
    const int style = *Uni(0, 3);
    std::string y;
    if (*Uni(0, 4) == 0) y += "%YAML 1.2\n---\n";
    if (comments) y += "# a hostile formation as YAML: [ { ' \"\n";
    if (style == 0) {
      Block(doc, 0, comments, &y);
    } else if (style == 1) {
      y += Flow(doc, comments) + "\n";
    } else {  // top level block, values flow
      for (auto it = doc.begin(); it != doc.end(); ++it) y += Key(it.key()) + ": " + Flow(it.value(), comments) + "\n";
    }
    const std::string brk = *rc::gen::element<std::string>("\n", "\r\n", "\r");
    if (brk != "\n") {
      std::string t;
      for (char ch : y) t += ch == '\n' ? brk : std::string(1, ch);
      y = t;
    }
    c.yaml = y;
    c.kind = std::string(style == 0   ? "block"
                         : style == 1 ? "flow"
                                      : "mixed") +
             (comments ? ", comments" : "") +
             (brk == "\n"   ? ", LF"
              : brk == "\r" ? ", CR"
                            : ", CRLF");
    return c;
  });
}

namespace yaml_internal {

inline uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

inline void Same(const char* what, double a, double b, std::vector<std::string>* bad) {
  if (Bits(a) != Bits(b)) {
    std::ostringstream os;
    os.precision(17);
    os << what << ": YAML " << b << " but JSON " << a;
    bad->push_back(os.str());
  }
}

inline void Same(const char* what, const std::optional<double>& a, const std::optional<double>& b,
                 std::vector<std::string>* bad) {
  if (a.has_value() != b.has_value())
    bad->push_back(std::string(what) + ": present in one file only");
  else if (a)
    Same(what, *a, *b, bad);
}

}  // namespace yaml_internal

/// Parses both texts; every difference between the two Formations (doubles by bits).
inline std::vector<std::string> YamlViolations(const YamlCase& c) {
  using yaml_internal::Same;
  std::vector<std::string> bad;
  Formation a, b;
  try {
    a = bearing_cert::ParseFormation(c.json, "hostile.json");
  } catch (const std::exception& e) {
    return {std::string("the JSON does not parse: ") + e.what()};
  }
  try {
    b = bearing_cert::ParseFormationYaml(c.yaml, "hostile.yaml");
  } catch (const std::exception& e) {
    return {std::string("the YAML does not parse: ") + e.what()};
  }
  if (a.name != b.name) bad.push_back("name: YAML \"" + b.name + "\" but JSON \"" + a.name + "\"");
  if (a.d != b.d || a.n() != b.n()) return {"dimension or agent count differ"};
  for (Eigen::Index k = 0; k < a.target.size(); ++k) Same("target", a.target[k], b.target[k], &bad);
  if (a.initial.has_value() != b.initial.has_value()) {
    bad.push_back("initial: present in one file only");
  } else if (a.initial) {
    for (Eigen::Index k = 0; k < a.initial->size(); ++k) Same("initial", (*a.initial)[k], (*b.initial)[k], &bad);
  }
  bool edges = a.m() == b.m();
  for (int k = 0; edges && k < a.m(); ++k) edges = a.edges[k].i == b.edges[k].i && a.edges[k].j == b.edges[k].j;
  if (!edges) bad.push_back("edges differ");
  if (a.leaders != b.leaders) bad.push_back("leaders differ");
  Same("gains.a", a.gains.a, b.gains.a, &bad);
  Same("gains.b", a.gains.b, b.gains.b, &bad);
  Same("gains.h", a.gains.h, b.gains.h, &bad);
  Same("gains.T", a.gains.T, b.gains.T, &bad);
  Same("gains.T_bar", a.gains.T_bar, b.gains.T_bar, &bad);
  Same("gamma", a.gamma, b.gamma, &bad);
  return bad;
}

}  // namespace bc_test

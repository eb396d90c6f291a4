// The YAML front end of formation files (yaml-cpp's event parser, so that no
// node tree is built and no alias is ever expanded): the document is converted
// to the nlohmann::json value the JSON front end gives for the same data, and
// everything YAML can say that JSON cannot is refused in one line with its
// position.
#include "lib/internal/yaml_to_json.h"

#include <locale.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "lib/errors.h"
#include "lib/internal/strict_json.h"

namespace bearing_cert::internal {
namespace {

using nlohmann::json;

// ":LINE:COL", 1-based, or "" for yaml-cpp's null mark.
std::string Where(const YAML::Mark& m) {
  if (m.is_null() || m.line < 0 || m.column < 0) return "";
  return ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// Offset of the first byte of s that is not well-formed UTF-8 (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
size_t IllFormedUtf8(const std::string& s) {
  const size_t n = s.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c == 0xE0) {
      len = 3;
      lo = 0xA0;
    } else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) {
      len = 3;
    } else if (c == 0xED) {
      len = 3;
      hi = 0x9F;
    } else if (c == 0xF0) {
      len = 4;
      lo = 0x90;
    } else if (c >= 0xF1 && c <= 0xF3) {
      len = 4;
    } else if (c == 0xF4) {
      len = 4;
      hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
    if (c1 < lo || c1 > hi) return i;
    for (size_t k = 2; k < len; ++k) {
      const unsigned char ck = static_cast<unsigned char>(s[i + k]);
      if (ck < 0x80 || ck > 0xBF) return i;
    }
    i += len;
  }
  return std::string::npos;
}

// Never echo raw control or non-ASCII bytes of a hostile file.
std::string Sanitized(std::string s) {
  for (char& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
  if (s.size() > 200) s = s.substr(0, 197) + "...";
  return s;
}

// --- The YAML 1.2 core schema (YAML 1.2.2, §10.3.2) for plain scalars --------
// null:    null | Null | NULL | ~ | (empty)
// bool:    true | True | TRUE | false | False | FALSE
// integer: [-+]?[0-9]+ | 0o[0-7]+ | 0x[0-9a-fA-F]+
// float:   [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
//          | [-+]?\.(inf|Inf|INF) | \.nan | \.NaN | \.NAN
// anything else is a string. Quoted and block scalars are always strings, and
// so YAML 1.1's yes/no/on/off, 0777 octals, 1_000 and sexagesimals are strings
// (and a formation file refuses them where it needs a number).
enum class Plain { kNull, kTrue, kFalse, kDecimal, kOctal, kHex, kFloat, kNonFinite, kString };

bool IsDec(char c) { return c >= '0' && c <= '9'; }
bool IsOct(char c) { return c >= '0' && c <= '7'; }
bool IsHex(char c) { return IsDec(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

// s[from..] is non-empty and every character satisfies pred.
bool AllFrom(const std::string& s, size_t from, bool (*pred)(char)) {
  if (from >= s.size()) return false;
  for (size_t k = from; k < s.size(); ++k)
    if (!pred(s[k])) return false;
  return true;
}

bool IsCoreFloat(const std::string& s) {
  const size_t n = s.size();
  size_t i = 0, int_digits = 0, frac_digits = 0;
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < n && IsDec(s[i])) ++i, ++int_digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && IsDec(s[i])) ++i, ++frac_digits;
    if (int_digits == 0 && frac_digits == 0) return false;
  } else if (int_digits == 0) {
    return false;
  }
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exp_digits = 0;
    while (i < n && IsDec(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == n;
}

Plain Classify(const std::string& s) {
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return Plain::kNull;
  if (s == "true" || s == "True" || s == "TRUE") return Plain::kTrue;
  if (s == "false" || s == "False" || s == "FALSE") return Plain::kFalse;
  const size_t sign = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  if (AllFrom(s, sign, IsDec)) return Plain::kDecimal;
  if (s.size() > 2 && s[0] == '0' && s[1] == 'o' && AllFrom(s, 2, IsOct)) return Plain::kOctal;
  if (s.size() > 2 && s[0] == '0' && s[1] == 'x' && AllFrom(s, 2, IsHex)) return Plain::kHex;
  if (IsCoreFloat(s)) return Plain::kFloat;
  const std::string t = s.substr(sign);
  if (t == ".inf" || t == ".Inf" || t == ".INF") return Plain::kNonFinite;
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return Plain::kNonFinite;
  return Plain::kString;
}

// strtod in the C locale, whatever the process's locale: the value nlohmann's
// lexer gives for the same digits (glibc's strtod rounds correctly).
double ToDouble(const std::string& s) {
  static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
  if (c_locale == static_cast<locale_t>(nullptr)) return std::strtod(s.c_str(), nullptr);
  return strtod_l(s.c_str(), nullptr, c_locale);
}

// As nlohmann's lexer: a non-negative integer is unsigned, a negative one
// signed, and one out of 64-bit range becomes the nearest double.
json DecimalInteger(const std::string& s) {
  const std::string t = s[0] == '+' ? s.substr(1) : s;
  errno = 0;
  if (t[0] == '-') {
    const long long v = std::strtoll(t.c_str(), nullptr, 10);
    if (errno != ERANGE) return json(static_cast<json::number_integer_t>(v));
  } else {
    const unsigned long long v = std::strtoull(t.c_str(), nullptr, 10);
    if (errno != ERANGE) return json(static_cast<json::number_unsigned_t>(v));
  }
  return json(ToDouble(t));
}

json BasedInteger(const std::string& digits, int base) {
  errno = 0;
  const unsigned long long v = std::strtoull(digits.c_str(), nullptr, base);
  if (errno != ERANGE) return json(static_cast<json::number_unsigned_t>(v));
  double x = 0;
  for (char c : digits) x = x * base + (IsDec(c) ? c - '0' : (c | 0x20) - 'a' + 10);
  return json(x);
}

// "tag:yaml.org,2002:int" as the file wrote it ("!!int").
std::string ShowTag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  if (tag.compare(0, core.size(), core) == 0) return PrintableKey("!!" + tag.substr(core.size()));
  return PrintableKey(tag);
}

// The deepest nesting of flow collections ([...] and {...}) in text, and
// where it first goes past `limit`, found without parsing: yaml-cpp's scanner
// holds every token of an unclosed flow collection that could still turn out
// to be a key, so a run of '[' would cost hundreds of bytes of memory per byte
// before the converter's own depth check ever saw an event. A lexical
// approximation that never counts brackets inside comments, quoted scalars,
// block scalars or block-context plain scalars (which is all a bracket can be
// besides a flow indicator); the converter checks the exact depth.
struct FlowNesting {
  bool too_deep = false;
  size_t line = 0, col = 0;  // 1-based, of the bracket past the limit
};

FlowNesting ScanFlowNesting(const std::string& text, int limit) {
  FlowNesting r;
  const size_t n = text.size();
  int depth = 0;
  size_t line = 1, line_start = 0;
  bool node_start = true;  // block context: a node may begin here
  char prev = '[';         // flow context: the last significant character
  auto space = [&](size_t k) {
    return k >= n || text[k] == ' ' || text[k] == '\t' || text[k] == '\n' || text[k] == '\r';
  };
  auto newline = [&](size_t k) {
    ++line;
    line_start = k + 1;
  };
  auto indent_of = [&](size_t start) {
    size_t k = start;
    while (k < n && text[k] == ' ') ++k;
    return k - start;
  };
  for (size_t k = 0; k < n; ++k) {
    const char c = text[k];
    if (c == '\n') {
      newline(k);
      if (depth == 0) node_start = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool after_space = k == line_start || space(k - 1);
    if (c == '#' && after_space) {  // a comment, to the end of the line
      while (k + 1 < n && text[k + 1] != '\n') ++k;
      continue;
    }
    const bool quote_start =
        depth == 0 ? node_start : (prev == '[' || prev == '{' || prev == ',' || prev == ':' || prev == '?');
    if ((c == '"' || c == '\'') && quote_start) {  // a quoted scalar, maybe over several lines
      for (++k; k < n; ++k) {
        if (text[k] == '\n') newline(k);
        if (c == '"' && text[k] == '\\') {
          if (k + 1 < n && text[k + 1] == '\n') newline(k + 1);
          ++k;
        } else if (text[k] == c) {
          if (c == '\'' && k + 1 < n && text[k + 1] == '\'') {
            ++k;
          } else {
            break;
          }
        }
      }
      node_start = false;
      prev = '"';
      continue;
    }
    if (depth > 0) {
      if (c == '[' || c == '{') {
        if (++depth > limit && !r.too_deep) {
          r.too_deep = true;
          r.line = line;
          r.col = k - line_start + 1;
          return r;
        }
      } else if (c == ']' || c == '}') {
        --depth;
        if (depth == 0) node_start = false;
      }
      prev = c;
      continue;
    }
    // Block context.
    if (!node_start) {
      if (c == ':' && space(k + 1)) node_start = true;  // the value of a key
      continue;
    }
    if (c == '[' || c == '{') {
      depth = 1;
      prev = c;
      if (depth > limit) {
        r.too_deep = true;
        r.line = line;
        r.col = k - line_start + 1;
        return r;
      }
      continue;
    }
    if ((c == '-' || c == '?' || c == ':') && space(k + 1)) continue;  // an entry, a key or a value: a node may follow
    if (k == line_start && (text.compare(k, 3, "---") == 0 || text.compare(k, 3, "...") == 0) && space(k + 3)) {
      k += 2;
      continue;
    }
    if (c == '&' || c == '!') {  // an anchor or a tag before the node (refused later)
      while (k + 1 < n && !space(k + 1)) ++k;
      continue;
    }
    if (c == '|' || c == '>') {  // a block scalar: the lines indented more than this one
      const size_t own = indent_of(line_start);
      while (k < n && text[k] != '\n') ++k;
      while (k < n) {  // k is at a newline
        const size_t next = k + 1;
        const size_t ind = indent_of(next);
        const bool blank = next + ind >= n || text[next + ind] == '\n' || text[next + ind] == '\r';
        if (!blank && ind <= own) break;
        newline(k);
        k = next + ind;
        while (k < n && text[k] != '\n') ++k;
      }
      if (k < n) --k;  // the loop sees the newline
      continue;
    }
    node_start = false;  // a plain scalar: brackets in it are text
  }
  return r;
}

const char kAliasRule[] =
    "aliases are not allowed in formation files: write each value out (a guard against alias bombs)";

// Thrown by a Converter that looks for a key's position.
struct Found {
  YAML::Mark mark;
};

// Builds the JSON value from yaml-cpp's events. Keys of messages are paths as
// the formation Parser names them ("gains.b", "edges[2][1]").
class Converter : public YAML::EventHandler {
 public:
  // target: when set, the converter only looks for that key's position and
  // throws Found there.
  Converter(const std::string& source, int max_depth, const std::string& what, const std::string* target)
      : source_(source), max_depth_(max_depth), what_(what), target_(target) {}

  json TakeRoot() { return std::move(root_); }

  void OnDocumentStart(const YAML::Mark& /*mark*/) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Properties(mark, anchor, "?", true);
    if (KeyExpected())
      Fail(mark, MapPath(), "an empty or null key: keys in formation files must be strings (quote them)");
    Place(mark, json(nullptr));
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    Fail(mark, ContextPath(), std::string("an alias (*): ") + kAliasRule);
  }

  void OnAnchor(const YAML::Mark& mark, const std::string& name) override {
    Fail(mark, ContextPath(), "&" + PrintableKey(name) + ": anchors and " + kAliasRule);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    Properties(mark, anchor, tag, true);
    if (IllFormedUtf8(value) != std::string::npos)
      Fail(mark, ContextPath(), "ill-formed UTF-8 in a string (an escaped surrogate?): formation files are UTF-8");
    if (KeyExpected()) {
      Key(mark, tag, value);
      return;
    }
    Place(mark, Value(mark, tag, value));
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    Properties(mark, anchor, tag, false);
    if (KeyExpected()) Fail(mark, MapPath(), "a sequence as a key: keys in formation files must be strings");
    Open(mark, false);
  }
  void OnSequenceEnd() override { Close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    Properties(mark, anchor, tag, false);
    if (KeyExpected()) Fail(mark, MapPath(), "a mapping as a key: keys in formation files must be strings");
    Open(mark, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    bool map = false;
    json value;
    bool want_key = true;        // maps: the next node is a key
    std::string key;             // maps: the current key
    std::set<std::string> keys;  // maps: the keys read so far
    size_t count = 0;            // sequences: elements placed so far
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& path, const std::string& msg) const {
    throw InputError(source_ + Where(mark) + ": " + (path.empty() ? "" : path + ": ") + msg);
  }

  bool KeyExpected() const { return !stack_.empty() && stack_.back().map && stack_.back().want_key; }

  // The path of frame k's current child, appended to p.
  static void Step(const Frame& f, std::string* p) {
    if (f.map)
      *p += (p->empty() ? "" : ".") + PrintableKey(f.key);
    else
      *p += "[" + std::to_string(f.count) + "]";
  }
  // The path of the innermost open collection.
  std::string MapPath() const {
    std::string p;
    for (size_t k = 0; k + 1 < stack_.size(); ++k) Step(stack_[k], &p);
    return p.empty() ? "(top level)" : p;
  }
  // The path of the value about to be read (a map's value or a sequence's element).
  std::string NextPath() const {
    std::string p;
    for (const Frame& f : stack_) Step(f, &p);
    return p.empty() ? "(top level)" : p;
  }
  // Where an anchor, tag or bad string is: the map for a key, else the value.
  std::string ContextPath() const { return KeyExpected() ? MapPath() : NextPath(); }

  // Anchors (also refused by OnAnchor) and tags. "?" is yaml-cpp's non-specific
  // tag of an untagged node and "!" that of a quoted scalar (a string).
  void Properties(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& tag, bool scalar) const {
    if (anchor != YAML::NullAnchor) Fail(mark, ContextPath(), std::string("anchors and ") + kAliasRule);
    if (tag == "?" || (scalar && tag == "!")) return;
    Fail(mark, ContextPath(),
         ShowTag(tag) +
             ": tags are not allowed in formation files: a value's type is its YAML 1.2 core-schema type "
             "(quote a string)");
  }

  void Key(const YAML::Mark& mark, const std::string& tag, const std::string& key) {
    if (tag == "?") {
      const Plain kind = Classify(key);
      if (kind == Plain::kNull)
        Fail(mark, MapPath(), "an empty or null key: keys in formation files must be strings (quote them)");
      if (kind != Plain::kString)
        Fail(mark, MapPath(),
             Sanitized(key) + ": is not a string but a YAML " +
                 (kind == Plain::kTrue || kind == Plain::kFalse ? "boolean" : "number") +
                 ": keys in formation files must be strings (quote it)");
      if (key == "<<") Fail(mark, MapPath(), "<<: merge keys and " + std::string(kAliasRule));
    }
    Frame& top = stack_.back();
    const bool fresh = top.keys.insert(key).second;
    top.key = key;
    if (!fresh)
      Fail(mark, NextPath(),
           "duplicate key: each key may appear only once in an object (which value would count is ambiguous)");
    top.want_key = false;
    if (target_ && NextPath() == *target_) throw Found{mark};
  }

  json Value(const YAML::Mark& mark, const std::string& tag, const std::string& s) const {
    if (tag == "!") return json(s);
    switch (Classify(s)) {
      case Plain::kNull: return json(nullptr);
      case Plain::kTrue: return json(true);
      case Plain::kFalse: return json(false);
      case Plain::kDecimal: return DecimalInteger(s);
      case Plain::kOctal: return BasedInteger(s.substr(2), 8);
      case Plain::kHex: return BasedInteger(s.substr(2), 16);
      case Plain::kFloat: {
        const double x = ToDouble(s);
        if (!std::isfinite(x))
          Fail(mark, NextPath(), Sanitized(s) + ": number overflow: numbers in formation files must be finite");
        return json(x);
      }
      case Plain::kNonFinite:
        Fail(mark, NextPath(), s + ": infinite and NaN numbers are not allowed in formation files");
      case Plain::kString: break;
    }
    return json(s);
  }

  // Before a value (not a key) is read: is it the one looked for? Map values
  // were matched at their key.
  void Locate(const YAML::Mark& mark) const {
    if (target_ && (stack_.empty() || !stack_.back().map) && NextPath() == *target_) throw Found{mark};
  }

  void Place(const YAML::Mark& mark, json v) {
    Locate(mark);
    Attach(std::move(v));
  }

  void Attach(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return;
    }
    Frame& top = stack_.back();
    if (top.map) {
      top.value[top.key] = std::move(v);
      top.want_key = true;
    } else {
      top.value.push_back(std::move(v));
      ++top.count;
    }
  }

  void Open(const YAML::Mark& mark, bool map) {
    Locate(mark);
    if (static_cast<long long>(stack_.size()) + 1 > max_depth_)
      Fail(mark, "", "YAML nested deeper than " + std::to_string(max_depth_) + " levels: not " + what_);
    Frame f;
    f.map = map;
    f.value = map ? json::object() : json::array();
    stack_.push_back(std::move(f));
  }

  void Close() {
    json v = std::move(stack_.back().value);
    stack_.pop_back();
    Attach(std::move(v));
  }

  const std::string& source_;
  const int max_depth_;
  const std::string& what_;
  const std::string* target_;
  std::vector<Frame> stack_;
  json root_;
};

// Handles the document after the first: there must be none.
class NoSecondDocument : public YAML::EventHandler {
 public:
  explicit NoSecondDocument(const std::string& source) : source_(source) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    throw InputError(source_ + Where(mark) +
                     ": a second YAML document: a formation file is exactly one document (remove the '---' "
                     "or '...' and what follows)");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  const std::string& source_;
};

}  // namespace

nlohmann::json ParseStrictYaml(const std::string& text, const std::string& source, int max_depth,
                               const std::string& what) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(source + ": the file is empty: expected a YAML mapping");
  const size_t bad = IllFormedUtf8(text);
  if (bad != std::string::npos) {
    size_t line = 1, col = 1;
    for (size_t k = 0; k < bad; ++k) {
      if (text[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[bad])));
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ill-formed UTF-8 byte " +
                     byte + ": YAML formation files are UTF-8");
  }
  const FlowNesting nesting = ScanFlowNesting(text, max_depth);
  if (nesting.too_deep)
    throw InputError(source + ":" + std::to_string(nesting.line) + ":" + std::to_string(nesting.col) +
                     ": YAML nested deeper than " + std::to_string(max_depth) + " levels: not " + what);
  std::istringstream in(text);
  Converter converter(source, max_depth, what, nullptr);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(converter))
      throw InputError(source + ": the file is empty (no YAML document): expected a YAML mapping");
    NoSecondDocument second(source);
    parser.HandleNextDocument(second);
  } catch (const YAML::Exception& e) {
    // An alias of an anchor never defined: yaml-cpp refuses it before any event.
    if (e.msg.rfind(YAML::ErrorMsg::UNKNOWN_ANCHOR, 0) == 0)
      throw InputError(source + Where(e.mark) + ": an alias (*): " + kAliasRule);
    throw InputError(source + Where(e.mark) + ": malformed YAML: " + Sanitized(e.msg));
  }
  return converter.TakeRoot();
}

std::string YamlPosition(const std::string& text, const std::string& key) {
  try {
    std::istringstream in(text);
    const std::string none;
    Converter converter(none, INT_MAX, none, &key);
    YAML::Parser parser(in);
    parser.HandleNextDocument(converter);
  } catch (const Found& found) {
    return Where(found.mark);
  } catch (...) {
    // Not valid: no position.
  }
  return "";
}

}  // namespace bearing_cert::internal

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
#include <algorithm>
#include <istream>
#include <set>
#include <sstream>
#include <streambuf>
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
// signed, and one out of 64-bit range becomes the nearest double (strtod
// rounds the exact value once, to nearest, ties to even).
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

// 0o... and 0x... (digits without the prefix): unsigned, or beyond 64 bits the
// double nearest to the exact integer, rounded once as DecimalInteger rounds
// the same integer written in decimal. Both bases are powers of two, so the
// digits are rewritten as hexadecimal (three bits per octal digit) and read as
// a C99 hexadecimal floating constant, which strtod rounds correctly.
json BasedInteger(const std::string& digits, int base) {
  errno = 0;
  const unsigned long long v = std::strtoull(digits.c_str(), nullptr, base);
  if (errno != ERANGE) return json(static_cast<json::number_unsigned_t>(v));
  std::string hex = "0x";
  if (base == 16) {
    hex += digits;
  } else {
    std::string bits;  // most significant first, padded to whole hex digits
    for (char c : digits)
      for (int b = 2; b >= 0; --b) bits += static_cast<char>('0' + (((c - '0') >> b) & 1));
    bits.insert(0, (4 - bits.size() % 4) % 4, '0');
    for (size_t k = 0; k < bits.size(); k += 4) hex += "0123456789abcdef"[std::stoi(bits.substr(k, 4), nullptr, 2)];
  }
  return json(ToDouble(hex));
}

// "tag:yaml.org,2002:int" as the file wrote it ("!!int").
std::string ShowTag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  if (tag.compare(0, core.size(), core) == 0) return PrintableKey("!!" + tag.substr(core.size()));
  return PrintableKey(tag);
}

// The deepest nesting of flow collections ([...] and {...}) in text, and
// where it first goes past `limit`, and the first directive other than
// %YAML 1.2, found without parsing: yaml-cpp's scanner holds every token of an
// unclosed flow collection that could still turn out to be a key, so a run of
// '[' would cost hundreds of bytes of memory per byte before the converter's
// own depth check ever saw an event. A lexer that follows yaml-cpp's tokens
// (its scanner.cpp and exp.h): brackets are flow indicators except in
// comments, quoted scalars, block scalars, tags and block-context plain
// scalars; a quote opens a quoted scalar only where a token starts (in flow
// context `a:'` is the plain scalar "a:'", and after a quoted key or a
// closing bracket `:` is a value indicator even without a space). Block
// indentation is approximated; the converter checks the exact depth, and the
// read-ahead bound of ParseStrictYaml bounds memory whatever this lexer misses.
struct Prescan {
  enum Problem { kNone, kTooDeep, kDirective } problem = kNone;
  size_t line = 0, col = 0;  // 1-based, of the bracket past the limit or the directive
  std::string directive;     // the directive's line, when problem == kDirective
};

bool IsBlankOrBreak(char c) { return c == ' ' || c == '\t' || c == '\n'; }

Prescan ScanPrescan(const std::string& text, int limit) {
  Prescan r;
  const size_t n = text.size();
  int depth = 0;
  size_t line = 1, line_start = 0;
  // Block context: a token (a node, an indicator) may start here.
  bool node_start = true;
  // Block context: the column of the innermost block collection opened on this line (yaml-cpp's top indent).
  size_t line_top = 0;
  size_t last_token_col = 0;  // block context: where the current token started
  // Flow context: after a quoted scalar or a closing bracket (yaml-cpp's m_canBeJSONFlow).
  bool json_like = false;
  auto end_or_blank = [&](size_t k) { return k >= n || IsBlankOrBreak(text[k]); };
  auto newline = [&](size_t k) {
    ++line;
    line_start = k + 1;
  };
  auto col_of = [&](size_t k) { return k - line_start; };  // 0-based
  auto indent_of = [&](size_t start) {
    size_t k = start;
    while (k < n && text[k] == ' ') ++k;
    return k - start;
  };
  auto fail = [&](Prescan::Problem p, size_t k) {
    r.problem = p;
    r.line = line;
    r.col = col_of(k) + 1;
    return r;
  };
  // Skips a quoted scalar opened at k; returns the index of its closing quote (or n - 1).
  auto skip_quoted = [&](size_t k) {
    const char q = text[k];
    for (++k; k < n; ++k) {
      if (text[k] == '\n') newline(k);
      if (q == '"' && text[k] == '\\') {
        if (k + 1 < n && text[k + 1] == '\n') newline(k + 1);
        ++k;
      } else if (text[k] == q) {
        if (q == '\'' && k + 1 < n && text[k + 1] == '\'') {
          ++k;
        } else {
          return k;
        }
      }
    }
    return n - 1;
  };
  auto to_line_end = [&](size_t k) {
    while (k + 1 < n && text[k + 1] != '\n') ++k;
    return k;
  };
  // A tag (yaml-cpp's Tag or, after "!<", URI characters) or an anchor/alias name from k; returns its last index.
  auto skip_property = [&](size_t k) {
    if (text[k] == '!' && k + 1 < n && text[k + 1] == '<') {
      for (k += 2; k < n && text[k] != '>' && !IsBlankOrBreak(text[k]) && text[k] != '{' && text[k] != '}'; ++k) {
      }
      return k < n && text[k] == '>' ? k : k - 1;
    }
    const bool tag = text[k] == '!';
    while (k + 1 < n && !IsBlankOrBreak(text[k + 1])) {
      const char c = text[k + 1];
      if (c == '[' || c == ']' || c == '{' || c == '}' || c == ',') break;
      if (tag && (c == '"' || c == '<' || c == '>' || c == '|' || c == '`' || c == '^' || c == '\\')) break;
      ++k;
    }
    return k;
  };
  for (size_t k = 0; k < n; ++k) {
    const char c = text[k];
    if (c == '\n') {
      newline(k);
      if (depth == 0) {
        node_start = true;
        line_top = 0;
      }
      continue;
    }
    if (c == ' ' || c == '\t') continue;
    // Here a token starts (or, in block context, a plain scalar goes on).
    if (depth == 0 && !node_start) {
      if (c == ':' && end_or_blank(k + 1)) {  // the value of a key: a node may follow
        node_start = true;
        line_top = last_token_col;
      } else if (c == '#' && IsBlankOrBreak(text[k - 1])) {
        k = to_line_end(k);
      }
      continue;  // brackets and quotes inside a block plain scalar are text
    }
    if (c == '#') {  // a comment, to the end of the line
      k = to_line_end(k);
      continue;
    }
    if (k == line_start && c == '%') {  // a directive: the only one allowed is %YAML 1.2
      const size_t end = to_line_end(k);
      std::string d = text.substr(k, end + 1 - k);
      const size_t hash = d.find(" #");
      if (hash != std::string::npos) d.erase(hash);
      std::istringstream words(d);
      std::string name, version, more;
      words >> name >> version >> more;
      if (!(name == "%YAML" && version == "1.2" && more.empty())) {
        r.directive = name;
        return fail(Prescan::kDirective, k);
      }
      k = end;
      continue;
    }
    if (k == line_start && (text.compare(k, 3, "---") == 0 || text.compare(k, 3, "...") == 0) && end_or_blank(k + 3)) {
      k += 2;
      node_start = true;
      json_like = false;
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > limit) return fail(Prescan::kTooDeep, k);
      json_like = false;
      continue;
    }
    if (c == ']' || c == '}') {
      if (depth > 0) --depth;
      json_like = true;
      node_start = true;  // block context: after a flow collection, a token
      continue;
    }
    if (c == '\'' || c == '"') {  // a quoted scalar, maybe over several lines
      last_token_col = col_of(k);
      k = skip_quoted(k);
      json_like = true;
      node_start = false;
      continue;
    }
    if (c == '&' || c == '*' || c == '!') {  // an anchor, an alias or a tag (all refused later)
      k = skip_property(k);
      json_like = false;
      continue;
    }
    if (depth > 0) {  // flow context
      const bool indicator = c == ',' || ((c == '?' || c == '-') && end_or_blank(k + 1)) ||
                             (c == ':' && (json_like || end_or_blank(k + 1) || text[k + 1] == ',' ||
                                           text[k + 1] == ']' || text[k + 1] == '}'));
      json_like = false;
      if (indicator) continue;
      // A plain scalar, maybe over several lines: it ends at a flow indicator, ": ", " #" or a document marker.
      for (; k + 1 < n; ++k) {
        const char x = text[k + 1];
        if (x == ',' || x == '[' || x == ']' || x == '{' || x == '}') break;
        if (x == ':' && (end_or_blank(k + 2) || text[k + 2] == ',' || text[k + 2] == ']' || text[k + 2] == '}')) break;
        if (x == '#' && IsBlankOrBreak(text[k])) break;
        if (x == '\n') {
          if ((text.compare(k + 2, 3, "---") == 0 || text.compare(k + 2, 3, "...") == 0) && end_or_blank(k + 5)) break;
          newline(k + 1);
        }
      }
      continue;
    }
    // Block context, where a token starts.
    if ((c == '-' || c == '?' || c == ':') && end_or_blank(k + 1)) {  // an entry, a key or a value
      line_top = col_of(k);
      continue;
    }
    if (c == '|' || c == '>') {      // a block scalar: the lines indented more than its collection
      size_t indent = line_top + 1;  // yaml-cpp: the top indent + 1, or + the indentation indicator
      bool detect = true;
      for (size_t h = k + 1; h < n && h <= k + 2 && (text[h] == '+' || text[h] == '-' || IsDec(text[h])); ++h)
        if (text[h] >= '1' && text[h] <= '9') {
          indent = line_top + static_cast<size_t>(text[h] - '0');
          detect = false;
        }
      size_t nl = text.find('\n', k);  // the end of the indicator's line
      while (nl != std::string::npos) {
        const size_t next = nl + 1, ind = indent_of(next);
        if (next + ind < n && text[next + ind] != '\n') {  // not an empty line
          if (detect) indent = std::max(indent, ind);
          detect = false;
          if (ind < indent) break;
        }
        newline(nl);
        nl = text.find('\n', next);
      }
      k = nl == std::string::npos ? n : nl - 1;  // the loop sees the newline that ends the scalar
      node_start = false;
      continue;
    }
    last_token_col = col_of(k);
    node_start = false;  // a plain scalar: brackets and quotes in it are text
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
    Open(mark, tag, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    Open(mark, tag, anchor, true);
  }
  void OnMapEnd() override { Close(); }

  // The offset of the last node reported (see ReadAheadBound).
  size_t reported() const { return reported_; }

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
  void Properties(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& tag, bool scalar) {
    if (mark.pos > 0) reported_ = std::max(reported_, static_cast<size_t>(mark.pos));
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
      case Plain::kDecimal: return Finite(mark, s, DecimalInteger(s));
      case Plain::kOctal: return Finite(mark, s, BasedInteger(s.substr(2), 8));
      case Plain::kHex: return Finite(mark, s, BasedInteger(s.substr(2), 16));
      case Plain::kFloat: return Finite(mark, s, json(ToDouble(s)));
      case Plain::kNonFinite:
        Fail(mark, NextPath(), s + ": infinite and NaN numbers are not allowed in formation files");
      case Plain::kString: break;
    }
    return json(s);
  }

  // A number beyond the doubles (an integer or a float written too large) is refused as JSON refuses it.
  json Finite(const YAML::Mark& mark, const std::string& s, json v) const {
    if (v.is_number_float() && !std::isfinite(v.get<double>()))
      Fail(mark, NextPath(), Sanitized(s) + ": number overflow: numbers in formation files must be finite");
    return v;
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

  void Open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, bool map) {
    Properties(mark, anchor, tag, false);
    if (KeyExpected())
      Fail(mark, MapPath(),
           std::string(map ? "a mapping" : "a sequence") + " as a key: keys in formation files must be strings");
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
  size_t reported_ = 0;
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

// YAML 1.2 line breaks (§5.4: CRLF, CR and LF, each one break) as LF, the
// only break yaml-cpp knows besides CRLF (it reads a lone CR as text, so that a
// comment would swallow the rest of a CR-only file). Scalars lose nothing: YAML
// normalises every line break in their content to LF anyway. Lines and columns
// stay those of the file. Returns text itself when it holds no CR.
const std::string& WithLfBreaks(const std::string& text, std::string* storage) {
  if (text.find('\r') == std::string::npos) return text;
  storage->clear();
  storage->reserve(text.size());
  for (size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '\r') {
      *storage += text[k];
    } else {
      *storage += '\n';
      if (k + 1 < text.size() && text[k + 1] == '\n') ++k;
    }
  }
  return *storage;
}

// The stream yaml-cpp reads, a chunk at a time, refusing to hand on more than
// kLimit bytes past the last node the converter was told of: yaml-cpp's
// scanner keeps every token behind a potential simple key (a flow collection
// that could still turn out to be a key: `[[1, 1, ...]]`, `{...}` at the top,
// `- [...]`) until it is resolved, about 130 bytes per byte of text, so a
// bound on the read-ahead is a bound on its memory, whatever the lexer of
// ScanPrescan may have missed.
class ReadAheadBound : public std::streambuf {
 public:
  static constexpr size_t kLimit = 1 << 19;
  static constexpr size_t kChunk = 4096;
  struct Exceeded {
    size_t from;  // offset of the last node reported
  };
  ReadAheadBound(const std::string& text, const Converter& converter) : text_(text), converter_(converter) {}

 protected:
  int_type underflow() override {
    if (next_ >= text_.size()) return traits_type::eof();
    if (next_ > converter_.reported() + kLimit) throw Exceeded{converter_.reported()};
    const size_t len = std::min(kChunk, text_.size() - next_);
    char* p = const_cast<char*>(text_.data()) + next_;
    setg(p, p, p + len);
    next_ += len;
    return traits_type::to_int_type(*p);
  }

 private:
  const std::string& text_;
  const Converter& converter_;
  size_t next_ = 0;
};

}  // namespace

nlohmann::json ParseStrictYaml(const std::string& raw, const std::string& source, int max_depth,
                               const std::string& what) {
  std::string normalised;
  const std::string& text = WithLfBreaks(raw, &normalised);
  if (text.find_first_not_of(" \t\n") == std::string::npos)
    throw InputError(source + ": the file is empty: expected a YAML mapping");
  auto at = [&](size_t line, size_t col) { return source + ":" + std::to_string(line) + ":" + std::to_string(col); };
  const size_t bad = IllFormedUtf8(text);
  if (bad != std::string::npos) {
    const auto [line, col] = LineColumn(text, bad);
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[bad])));
    throw InputError(at(line, col) + ": ill-formed UTF-8 byte " + byte + ": YAML formation files are UTF-8");
  }
  const Prescan pre = ScanPrescan(text, max_depth);
  if (pre.problem == Prescan::kTooDeep)
    throw InputError(at(pre.line, pre.col) + ": YAML nested deeper than " + std::to_string(max_depth) +
                     " levels: not " + what);
  if (pre.problem == Prescan::kDirective)
    throw InputError(at(pre.line, pre.col) + ": " + Sanitized(pre.directive) + ": " +
                     (pre.directive == "%YAML"
                          ? "only YAML 1.2 is read (under YAML 1.1, 010 is 8 and yes is true): write %YAML 1.2 or "
                            "remove the directive"
                      : pre.directive == "%TAG"
                          ? "tag directives are not allowed in formation files (tags are not either)"
                          : "unknown YAML directive: the only one allowed is %YAML 1.2"));
  Converter converter(source, max_depth, what, nullptr);
  ReadAheadBound buffer(text, converter);
  std::istream in(&buffer);
  in.exceptions(std::ios::badbit);  // rethrow what the buffer throws
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(converter))
      throw InputError(source + ": the file is empty (no YAML document): expected a YAML mapping");
    NoSecondDocument second(source);
    parser.HandleNextDocument(second);
  } catch (const ReadAheadBound::Exceeded& e) {
    const auto [line, col] = LineColumn(text, e.from);
    throw InputError(at(line, col) + ": more than " + std::to_string(ReadAheadBound::kLimit) +
                     " bytes of YAML from here make no complete node (a scalar that long, a flow collection that "
                     "long where a key could start, or deep nesting): yaml-cpp would hold them all in memory: not " +
                     what + " (write long lists in block style, or the file as JSON)");
  } catch (const YAML::Exception& e) {
    // An alias of an anchor never defined: yaml-cpp refuses it before any event.
    if (e.msg.rfind(YAML::ErrorMsg::UNKNOWN_ANCHOR, 0) == 0)
      throw InputError(source + Where(e.mark) + ": an alias (*): " + kAliasRule);
    throw InputError(source + Where(e.mark) + ": malformed YAML: " + Sanitized(e.msg));
  }
  return converter.TakeRoot();
}

std::string YamlPosition(const std::string& raw, const std::string& key) {
  try {
    std::string normalised;
    const std::string& text = WithLfBreaks(raw, &normalised);
    const std::string none;
    Converter converter(none, INT_MAX, none, &key);
    ReadAheadBound buffer(text, converter);
    std::istream in(&buffer);
    in.exceptions(std::ios::badbit);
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

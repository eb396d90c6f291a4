// The strict JSON front end every input file shares (formations, robot
// profiles): bytes read once within a size limit; empty files, deep nesting,
// duplicate keys and malformed JSON reported in one line with the position.
#include "lib/internal/strict_json.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <utility>
#include <vector>

#include "lib/errors.h"

namespace bearing_cert::internal {

// A key as it may appear in a one-line message: as is when it is printable
// ASCII, else JSON-quoted with \u escapes (never raw control or non-ASCII bytes).
std::string PrintableKey(const std::string& key) {
  const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
  });
  if (plain) return key;
  try {
    return json(key).dump(-1, ' ', true, json::error_handler_t::replace);
  } catch (...) {
    return "<unprintable key>";
  }
}

std::string ShowJson(const json& v) {
  std::string s;
  try {
    s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  } catch (...) {
    s = "<unprintable>";
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

namespace {

// Nesting depth without recursion, so that hostile input cannot exhaust the stack.
int MaxDepth(const std::string& text) {
  int depth = 0, best = 0;
  bool in_string = false, escape = false;
  for (char c : text) {
    if (in_string) {
      if (escape)
        escape = false;
      else if (c == '\\')
        escape = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{')
      best = std::max(best, ++depth);
    else if (c == ']' || c == '}')
      --depth;
  }
  return best;
}

// Thrown by the parser callback when an object repeats a key.
struct DuplicateKey {
  std::string path;   // e.g. "edges" or "gains.a"
  size_t key_number;  // 1-based count of keys read so far, to find the position
};

// Parser callback that rejects a key repeated in the same object, at any depth:
// JSON (RFC 8259) leaves such a file's meaning open, and nlohmann would keep the
// last value silently. Tracks the path of the value being read for the message.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        NewElement();
        stack_.push_back(Frame{event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        ++keys_;
        Frame& top = stack_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) throw DuplicateKey{Path(), keys_};
        break;
      }
      case json::parse_event_t::value: NewElement(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end: stack_.pop_back(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;  // objects: the keys read so far
    std::string key;             // objects: the current key
    size_t count;                // arrays: elements started so far
  };
  void NewElement() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().count;
  }
  std::string Path() const {
    std::string p;
    for (const Frame& f : stack_) {
      if (f.object)
        p += (p.empty() ? "" : ".") + PrintableKey(f.key);
      else
        p += "[" + std::to_string(f.count - 1) + "]";
    }
    return p;
  }
  std::vector<Frame> stack_;
  size_t keys_ = 0;
};

// Moves (line, col) past text[k]: CRLF, CR and LF are one line break each.
void StepPosition(const std::string& text, size_t k, size_t* line, size_t* col) {
  const char c = text[k];
  if (c == '\n' || (c == '\r' && (k + 1 >= text.size() || text[k + 1] != '\n'))) {
    ++*line;
    *col = 1;
  } else if (c != '\r') {
    ++*col;
  }
}

// 1-based line and column (in bytes) of the opening quote of the key_number-th
// object key of text. text is valid JSON up to that key (the parser read it), so
// a string is a key exactly when it follows '{' or ',' inside an object.
std::pair<size_t, size_t> KeyPosition(const std::string& text, size_t key_number) {
  std::vector<char> open;
  bool expect_key = false;
  size_t line = 1, col = 1, keys = 0;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '"') {
      if (!open.empty() && open.back() == '{' && expect_key && ++keys == key_number) return {line, col};
      expect_key = false;
      for (++k, ++col; k < text.size() && text[k] != '"'; ++k, ++col)
        if (text[k] == '\\') ++k, ++col;  // strings hold no raw newline
    } else if (c == '{' || c == '[') {
      open.push_back(c);
      expect_key = c == '{';
    } else if (c == '}' || c == ']') {
      if (!open.empty()) open.pop_back();
    } else if (c == ',') {
      expect_key = !open.empty() && open.back() == '{';
    }
    StepPosition(text, k, &line, &col);
  }
  return {0, 0};
}

}  // namespace

std::pair<size_t, size_t> LineColumn(const std::string& text, size_t offset) {
  size_t line = 1, col = 1;
  for (size_t k = 0; k < offset && k < text.size(); ++k) StepPosition(text, k, &line, &col);
  return {line, col};
}

json ParseStrictJson(const std::string& text, const std::string& source, int max_depth, const std::string& what) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(source + ": the file is empty: expected a JSON object");
  if (MaxDepth(text) > max_depth)
    throw InputError(source + ": JSON nested deeper than " + std::to_string(max_depth) + " levels: not " + what);
  json root;
  DuplicateKeyGuard guard;
  try {
    root = json::parse(
        text, [&guard](int depth, json::parse_event_t event, json& parsed) { return guard(depth, event, parsed); });
  } catch (const DuplicateKey& dup) {
    const auto [line, col] = KeyPosition(text, dup.key_number);
    const std::string where = line == 0 ? "" : ":" + std::to_string(line) + ":" + std::to_string(col);
    throw InputError(source + where + ": " + dup.path +
                     ": duplicate key: each key may appear only once in an object (which value would "
                     "count is ambiguous)");
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based byte offset; turn it into line:column.
    const auto [line, col] = LineColumn(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what_err = e.what();
    auto pos = what_err.find("parse error");
    if (pos != std::string::npos) what_err = what_err.substr(pos);
    // nlohmann's own "at line L, column C" counts only LF: the position above is the one to show.
    const size_t at = what_err.find(" at line ");
    const size_t colon = what_err.find(": ", at == std::string::npos ? 0 : at);
    if (at != std::string::npos && colon != std::string::npos) what_err.erase(at, colon - at);
    for (char& ch : what_err)  // never echo raw bytes of a hostile file
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed JSON: " + what_err);
  } catch (const json::exception& e) {
    throw InputError(source + ": malformed JSON: " + e.what());
  }
  return root;
}

std::string ReadInputBytes(const std::string& path, long long max_bytes, const std::string& kind) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot read the " + kind + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory, not a " + kind + "");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode))
    throw InputError(path + ": is not a regular file");
  if (S_ISREG(st.st_mode) && st.st_size > max_bytes)
    throw InputError(path + ": is " + std::to_string(st.st_size) + " bytes: " + kind + "s are limited to " +
                     std::to_string(max_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the " + kind + ": " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (static_cast<long long>(text.size()) > max_bytes)
      throw InputError(path + ": is larger than " + std::to_string(max_bytes) + " bytes: not a " + kind + "");
  }
  if (in.bad()) throw InputError(path + ": error while reading the " + kind + "");
  return text;
}

}  // namespace bearing_cert::internal

// The strict JSON front end of every input file (formation, robot profile).
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace bearing_cert::internal {

using json = nlohmann::json;

/// Parses text as one JSON value: an empty file, nesting deeper than
/// max_depth, a key repeated in an object and malformed JSON are each an
/// InputError "SOURCE[:LINE:COL]: ..."; `what` ends the depth message
/// ("... levels: not a formation file").
json ParseStrictJson(const std::string& text, const std::string& source, int max_depth, const std::string& what);

/// The bytes of a regular file, pipe or character device, read once and at
/// most max_bytes; `kind` names it in messages ("formation file").
/// @throws InputError when it cannot be read, is a directory or is too large.
std::string ReadInputBytes(const std::string& path, long long max_bytes, const std::string& kind);

/// 1-based line and column (in bytes) of text[offset], counting CRLF, CR and
/// LF each as one line break (YAML 1.2 §5.4; JSON's whitespace has all three).
std::pair<size_t, size_t> LineColumn(const std::string& text, size_t offset);

/// A key as a one-line message may show it: as is when printable ASCII, else
/// JSON-quoted with \u escapes.
std::string PrintableKey(const std::string& key);

/// A JSON value as a message shows it, at most 60 characters.
std::string ShowJson(const json& v);

}  // namespace bearing_cert::internal

// The YAML front end of formation files: one YAML document turned into the
// nlohmann::json value the JSON front end (strict_json.h) would give for the
// same data, so that one Parser checks both and their messages agree.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace bearing_cert::internal {

/// Parses text as one YAML 1.2 document of mappings, sequences and scalars
/// and converts it to JSON: mappings become objects (keys must be strings),
/// sequences arrays, plain scalars null/bool/integer/float/string by the
/// YAML 1.2 core schema and quoted or block scalars strings. What JSON cannot
/// say, or what a formation file has no use for, is an InputError
/// "SOURCE[:LINE:COL]: ...", one line each: an empty file, malformed YAML, a
/// second document, anchors and aliases (and merge keys), tags, keys that are
/// not strings, a key repeated in a mapping, nesting deeper than max_depth,
/// infinite, NaN or overflowing numbers and ill-formed UTF-8. `what` ends the
/// depth message ("... levels: not a formation file").
nlohmann::json ParseStrictYaml(const std::string& text, const std::string& source, int max_depth,
                               const std::string& what);

/// ":LINE:COL" (1-based) where text writes the value a message key names:
/// "(top level)" the document, "gains.b" the key b of the mapping gains,
/// "edges[2][1]" an element of a sequence (keys as PrintableKey shows them);
/// "" when there is no such value (a missing key) or text is not valid.
std::string YamlPosition(const std::string& text, const std::string& key);

}  // namespace bearing_cert::internal

// Reading and writing formation files (JSON, or YAML with the same schema).
#pragma once

#include <string>

#include "lib/formation.h"

namespace bearing_cert {

/// Limits on what a formation file may declare, so that hostile input fails
/// fast with a clear message instead of exhausting memory.
struct FormationLimits {
  long long max_file_bytes = 64LL << 20;  ///< 64 MiB: 200,000 agents in R³ with their edges fit easily
  /// YAML files also at most 8 MiB (block style: 200,000 agents in R² on a path
  /// graph): yaml-cpp reads about 2 MB/s and may hold ~130 bytes of memory per
  /// byte of flow-style input, so a hostile 64 MiB file would cost minutes and
  /// gigabytes. Larger formations are written as JSON.
  long long max_yaml_bytes = 8LL << 20;
  int max_agents = 200000;
  int max_dimension = 64;
  long long max_edges = 3000000;
  int max_json_depth = 32;  ///< nesting of arrays and objects (YAML: sequences and mappings)
  int max_errors = 20;      ///< errors reported together in one message (at least 1)
};

/// Parses a formation from JSON text. `source` names the input in messages.
/// @throws InputError for every violation of the file format (see README): one
///   line "SOURCE: KEY: VALUE: RULE" for the first error and, when the file has
///   independent others, "; and N more: KEY: RULE; ..." on the same line (at
///   most limits.max_errors in all, then "; ...").
Formation ParseFormation(const std::string& text, const std::string& source, const FormationLimits& limits = {});

/// Parses a formation from YAML text with exactly the JSON schema: the YAML
/// document is converted to JSON (lib/internal/yaml_to_json.h) and checked by
/// the same rules, so every message is ParseFormation's with the position
/// "SOURCE:LINE:COL: ..." of the key it names. Anchors, aliases, merge keys,
/// tags, non-string or repeated keys and a second document are errors.
/// @throws InputError as ParseFormation, and for what YAML adds.
Formation ParseFormationYaml(const std::string& text, const std::string& source, const FormationLimits& limits = {});

/// True when path names a YAML formation file: its name ends in ".yaml" or
/// ".yml" (any case). Decided by the name, never by the content; every other
/// name (a pipe, /dev/stdin, "<(...)") is JSON.
bool IsYamlPath(const std::string& path);

/// A formation together with the identity of the input it came from: the
/// path it was read from and the SHA-256 of exactly the bytes that were parsed.
struct Source {
  std::string path;
  std::string sha256;  ///< 64 lowercase hexadecimal digits
  Formation formation;
};

/// Reads the file's bytes once (a regular file, a pipe, /dev/stdin or a bash
/// process substitution `<(...)`), hashes them and parses the same bytes, as
/// YAML when IsYamlPath(path), else as JSON.
/// @throws InputError when the file cannot be read or is invalid.
Source LoadSource(const std::string& path, const FormationLimits& limits = {});

/// LoadSource(path, limits).formation.
/// @throws InputError when the file cannot be read or is invalid.
Formation LoadFormation(const std::string& path, const FormationLimits& limits = {});

/// Serialises a formation back to JSON text (round-trips through ParseFormation).
std::string FormationToJson(const Formation& f);

}  // namespace bearing_cert

// Reading and writing formation files (JSON).
#pragma once

#include <string>

#include "lib/formation.h"

namespace bearing_cert {

/// Limits on what a formation file may declare, so that hostile input fails
/// fast with a clear message instead of exhausting memory.
struct FormationLimits {
  long long max_file_bytes = 64LL << 20;  ///< 64 MiB: 200,000 agents in R³ with their edges fit easily
  int max_agents = 200000;
  int max_dimension = 64;
  long long max_edges = 3000000;
  int max_json_depth = 32;
};

/// Parses a formation from JSON text. `source` names the input in messages.
/// @throws InputError for every violation of the file format (see README).
Formation ParseFormation(const std::string& text, const std::string& source, const FormationLimits& limits = {});

/// A formation together with the identity of the input it came from: the
/// path it was read from and the SHA-256 of exactly the bytes that were parsed.
struct Source {
  std::string path;
  std::string sha256;  ///< 64 lowercase hexadecimal digits
  Formation formation;
};

/// Reads the file's bytes once (a regular file, a pipe, /dev/stdin or a bash
/// process substitution `<(...)`), hashes them and parses the same bytes.
/// @throws InputError when the file cannot be read or is invalid.
Source LoadSource(const std::string& path, const FormationLimits& limits = {});

/// LoadSource(path, limits).formation.
/// @throws InputError when the file cannot be read or is invalid.
Formation LoadFormation(const std::string& path, const FormationLimits& limits = {});

/// Serialises a formation back to JSON text (round-trips through ParseFormation).
std::string FormationToJson(const Formation& f);

}  // namespace bearing_cert

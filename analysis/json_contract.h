// The JSON output contract "bearing-cert/1" (docs/schema/README.md and
// docs/schema/*.json): the pieces every producer shares, so that the same
// thing is spelled the same way by every subcommand.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/formation.h"

namespace bearing_cert::contract {

/// The value of the `schema` key of every object.
inline constexpr const char* kSchema = "bearing-cert/1";

/// Said of a quantity whose value is null when the producer has nothing better to say.
inline constexpr const char* kNotFinite = "not a finite floating-point number (undefined or overflowed)";

/// A finite number, or null (JSON has no NaN nor infinity).
inline nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

/// A floating-point estimate or measurement: {"value": x, "certified": false};
/// when x is absent or not finite, value is null and "note" says why.
inline nlohmann::json Measured(const std::optional<double>& x, const std::string& why_null = kNotFinite) {
  nlohmann::json j;
  j["certified"] = false;
  if (x && std::isfinite(*x)) {
    j["value"] = *x;
  } else {
    j["value"] = nullptr;
    j["note"] = why_null.empty() ? std::string(kNotFinite) : why_null;
  }
  return j;
}
inline nlohmann::json Measured(double x, const std::string& why_null = kNotFinite) {
  return Measured(std::optional<double>(x), why_null);
}

/// A quantity with a proven enclosure: {"value", "lower", "upper", "certified": true}.
/// An infinite bound is null; a value that is not finite is null with a note.
inline nlohmann::json Enclosed(double value, double lower, double upper, const std::string& why_null = kNotFinite) {
  nlohmann::json j = Measured(value, why_null);
  j["certified"] = true;
  j["lower"] = Number(lower);
  j["upper"] = Number(upper);
  return j;
}

/// A measured judgement: true, false or null (undecided).
inline nlohmann::json Judged(const std::optional<bool>& b) {
  if (!b) return nullptr;
  return *b;
}

/// Measured judgements keyed by name: {"holds": true/false/null, "claim",
/// "figure": a measured quantity, "evidence"} (J: analysis::Judgement).
template <class J>
nlohmann::json JudgementsJson(const std::vector<J>& judgements) {
  nlohmann::json out = nlohmann::json::object();
  for (const J& x : judgements)
    out[x.name] = {{"holds", Judged(x.holds)},
                   {"claim", x.claim},
                   {"figure", Measured(x.figure, "no figure was measured")},
                   {"evidence", x.evidence}};
  return out;
}

/// A 64-bit seed, exact as a decimal string under `key` and as a number
/// (which tools reading doubles round above 2^53) under `key`_number.
inline void PutSeed(nlohmann::json& j, const std::string& key, std::uint64_t seed) {
  j[key] = std::to_string(seed);
  j[key + "_number"] = seed;
}

/// {"a", "b", "h", "T", "T_bar"}; T_bar is null for the schedule (3).
inline nlohmann::json GainsJson(const Gains& g) {
  return {{"a", g.a},
          {"b", g.b},
          {"h", g.h},
          {"T", g.T},
          {"T_bar", g.T_bar ? nlohmann::json(*g.T_bar) : nlohmann::json(nullptr)}};
}

/// Adds the envelope every object carries: schema, command, version and
/// input_sha256 (null when empty: `reproduce`, which lists its inputs).
inline void Stamp(nlohmann::json& j, const std::string& command, const std::string& version,
                  const std::string& input_sha256) {
  j["schema"] = kSchema;
  j["command"] = command;
  j["version"] = version;
  j["input_sha256"] = input_sha256.empty() ? nlohmann::json(nullptr) : nlohmann::json(input_sha256);
}

/// The object without its wall-clock durations, for files that must be
/// byte-reproducible (certificate.json, simulation.json).
inline nlohmann::json WithoutTiming(nlohmann::json j) {
  j.erase("timing");
  return j;
}

}  // namespace bearing_cert::contract

// Rendering of stage results as JSON (one object) and as readable text.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "lib/design.h"
#include "lib/formation.h"
#include "lib/spectrum.h"
#include "verify/certify.h"

namespace bearing_cert {

/// The quantity object of the contract (docs/schema/common.json): with an
/// enclosure {"value": estimate moved into it, "lower", "upper", "certified": true},
/// without {"value", "certified": false}. Non-finite numbers become null; a
/// null value carries "note": `why_null` (or a generic one when empty).
nlohmann::json Quantity(double value, const Interval* enclosure = nullptr, const std::string& why_null = "");

/// A finite double or null.
nlohmann::json Number(double x);

/// The `check` object: sizes, mode, rigidity verdict and witness, spectra.
nlohmann::json CheckJson(const Formation& f, const SpectrumResult& s, const CheckCertificate& c);
/// The `design` object: the `check` keys plus thresholds and conditions.
nlohmann::json DesignJson(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c);
/// The `certify` object: the `design` keys plus theorem and conclusion.
nlohmann::json CertifyJson(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c);

/// A floating-point value with 10 significant digits ("n/a", "inf", "-inf" when not finite).
std::string FormatValue(double x);
/// An enclosure as "[lower, upper]" with 10 significant digits, rounded
/// outward so the printed interval still encloses the exact value.
std::string FormatEnclosure(const Interval& x);
/// One bound of an enclosure, rounded up (`up`) or down.
std::string FormatBound(double x, bool up);

/// Human-readable reports of the same.
std::string CheckText(const Formation& f, const SpectrumResult& s, const CheckCertificate& c);
std::string DesignText(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c);
std::string CertifyText(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c);

}  // namespace bearing_cert

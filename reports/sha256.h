// SHA-256 (FIPS 180-4) of a byte string or a file, for the reports' input hash.
#pragma once

#include <string>

namespace bearing_cert {

/// SHA-256 of `bytes` as 64 lowercase hexadecimal digits.
std::string Sha256Hex(const std::string& bytes);

/// SHA-256 of the file's contents as 64 lowercase hexadecimal digits.
/// @throws InputError when the file cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace bearing_cert

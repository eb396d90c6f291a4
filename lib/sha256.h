// SHA-256 (FIPS 180-4) of a byte string or a file, through nettle:
// the input hash the reports record.
#pragma once

#include <string>
#include <string_view>

namespace bearing_cert {

/// SHA-256 of `bytes` as 64 lowercase hexadecimal digits.
std::string Sha256Hex(std::string_view bytes);

/// SHA-256 of the file's contents as 64 lowercase hexadecimal digits. Reads the
/// file once; for an input that can be read only once (a pipe, /dev/stdin),
/// hash the bytes you parsed instead (LoadSource in lib/formation_io.h does).
/// @throws InputError when the file cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace bearing_cert

// Tests of lib/sha256.h (nettle) against the FIPS 180-4 / NIST example digests.
#include "lib/sha256.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "lib/errors.h"

using bearing_cert::Sha256File;
using bearing_cert::Sha256Hex;

TEST_CASE("SHA-256 of the NIST example messages", "[lib][sha256]") {
  // FIPS 180-2 appendix B and the NIST CSRC examples.
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(Sha256Hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("SHA-256 around the 55/56/64-byte padding boundaries agrees for string and file", "[lib][sha256]") {
  // Messages of 55 and 56 bytes need one and two padding blocks: the file path
  // (buffered reads) and the string path must agree on each length.
  const std::string path = "bc_sha256_test.tmp";
  for (std::size_t len : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 119u, 120u, 1000u}) {
    const std::string msg(len, 'x');
    {
      std::ofstream out(path, std::ios::binary);
      out << msg;
    }
    CHECK(Sha256File(path) == Sha256Hex(msg));
  }
  std::remove(path.c_str());
  // Two known lengths: 56 bytes of 'a' crosses into a second block.
  CHECK(Sha256Hex(std::string(56, 'a')) == "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

TEST_CASE("SHA-256 of a missing file is an input error naming it", "[lib][sha256]") {
  CHECK_THROWS_AS(Sha256File("/nonexistent/bc.json"), bearing_cert::InputError);
  CHECK_THROWS_WITH(Sha256File("/nonexistent/bc.json"), Catch::Matchers::Contains("/nonexistent/bc.json"));
}

#include "lib/sha256.h"

#include <nettle/sha2.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "lib/errors.h"

namespace bearing_cert {
namespace {

// One nettle SHA-256 context, fed in pieces. nettle needs no library-wide
// initialisation (OpenSSL 3's EVP loads its provider on first use, and the
// library alone added about 7 ms to every start of the CLI).
class Digest {
 public:
  Digest() { sha256_init(&ctx_); }

  void Update(const char* data, std::size_t len) {
    if (len > 0) sha256_update(&ctx_, len, reinterpret_cast<const std::uint8_t*>(data));
  }

  std::string HexDigest() {
    std::uint8_t md[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx_, SHA256_DIGEST_SIZE, md);
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(2 * SHA256_DIGEST_SIZE);
    for (std::uint8_t b : md) {
      out += kHex[b >> 4];
      out += kHex[b & 0xf];
    }
    return out;
  }

 private:
  sha256_ctx ctx_;
};

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  Digest h;
  h.Update(bytes.data(), bytes.size());
  return h.HexDigest();
}

std::string Sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  Digest h;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    h.Update(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path + ": read failed");
  return h.HexDigest();
}

}  // namespace bearing_cert

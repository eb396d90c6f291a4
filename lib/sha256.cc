#include "lib/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "lib/errors.h"

namespace bearing_cert {
namespace {

// One EVP digest context, fed in pieces.
class Digest {
 public:
  Digest() : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256: OpenSSL could not initialise a digest");
  }

  void Update(const char* data, std::size_t len) {
    if (len > 0 && EVP_DigestUpdate(ctx_.get(), data, len) != 1)
      throw std::runtime_error("SHA-256: OpenSSL digest update failed");
  }

  std::string HexDigest() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &len) != 1)
      throw std::runtime_error("SHA-256: OpenSSL digest finalisation failed");
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(2 * len);
    for (unsigned int i = 0; i < len; ++i) {
      out += kHex[md[i] >> 4];
      out += kHex[md[i] & 0xf];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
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

#include "engine/sha256.h"

#include <nettle/sha2.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace wiresim {

// Nettle rather than OpenSSL's libcrypto: its SHA-256 is a plain function call, while
// libcrypto's EVP layer loads the system's OpenSSL configuration and provider tables on first
// use (5.2 M instructions, a fifth of a whole `wiresim run` of the TWBMR loop).

namespace {

std::string Hex(const std::uint8_t (&digest)[SHA256_DIGEST_SIZE]) {
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * SHA256_DIGEST_SIZE);
  for (const std::uint8_t b : digest) {
    hex += kHex[b >> 4];
    hex += kHex[b & 15];
  }
  return hex;
}

}  // namespace

std::string Sha256Hex(std::string_view data) {
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, data.size(), reinterpret_cast<const std::uint8_t*>(data.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  return Hex(digest);
}

std::string Sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  sha256_ctx ctx;
  sha256_init(&ctx);
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
    sha256_update(&ctx, static_cast<size_t>(in.gcount()), reinterpret_cast<std::uint8_t*>(buf));
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "'");
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  return Hex(digest);
}

}  // namespace wiresim

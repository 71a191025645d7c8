#include "pneumo/model/sha256.hpp"

#include <sodium.h>

#include "sodium_init.hpp"

namespace pneumo::model {

std::string Sha256Hex(std::string_view data) {
  detail::InitSodium();
  unsigned char digest[crypto_hash_sha256_BYTES];
  crypto_hash_sha256(digest, reinterpret_cast<const unsigned char*>(data.data()), data.size());
  char hex[2 * crypto_hash_sha256_BYTES + 1];
  sodium_bin2hex(hex, sizeof hex, digest, sizeof digest);
  return std::string(hex, 2 * crypto_hash_sha256_BYTES);
}

}  // namespace pneumo::model

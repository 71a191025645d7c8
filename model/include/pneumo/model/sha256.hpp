// SHA-256 (FIPS 180-4), by libsodium's crypto_hash_sha256: the hashes that bind a certificate or
// a validation block to the gains it checked, and the provenance of identified models.
#pragma once

#include <string>
#include <string_view>

namespace pneumo::model {

// SHA-256 of `data` as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view data);

}  // namespace pneumo::model

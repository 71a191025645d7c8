// Ed25519 signatures of gains files (libsodium), so that a bench runs only gains a known key
// (a CI job's, say) signed. The signature is embedded in the gains file it signs:
//
//   "signature": { "algorithm": "ed25519", "key_id": "<16 hex>", "value_base64": "<64 bytes>" }
//
// over SignedBytes: CanonicalJson of the whole file without its "signature" member. Embedded
// rather than detached because the gains file is what travels to the bench and what pneumo-run
// loads: a file copied without its signature is simply unsigned, never silently mismatched with
// another file's. Editing any field, pretty-printing aside, breaks it; so does validating again
// (the validation block changes): sign last.
//
// Keys are small JSON files: "pneumo.public_key/1" (OUT.pub) and "pneumo.secret_key/1" (OUT.key,
// mode 0600), each with the key in base64 and its key_id: the first 16 hex digits of SHA-256 of
// the 32-byte public key.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace pneumo::model {

struct PublicKey {
  std::string key_id;
  std::array<unsigned char, 32> bytes{};
};

struct SecretKey {
  std::string key_id;
  std::array<unsigned char, 64> bytes{};  // libsodium's: seed then public key
};

// Writes PREFIX.pub and PREFIX.key (0600) for a fresh key pair; refuses to overwrite either.
// Returns the key id.
std::string WriteNewKeyPair(const std::string& prefix);
// FormatError naming the file and the field for a malformed key file.
PublicKey ReadPublicKey(const std::string& path);
SecretKey ReadSecretKey(const std::string& path);
PublicKey PublicKeyOf(const SecretKey& key);

// What a signature covers.
std::string SignedBytes(const nlohmann::json& file);

// The "signature" block for `file` (its own "signature" member, if any, ignored).
nlohmann::json SignatureBlock(const nlohmann::json& file, const SecretKey& key);

struct SignatureCheck {
  bool good{};
  std::string message;  // "NAME: good signature by key ID" or why not
};

// Whether `file` (a parsed gains file named `name`) carries a good signature by `key`.
SignatureCheck VerifySignature(const nlohmann::json& file, const std::string& name,
                               const PublicKey& key);

}  // namespace pneumo::model

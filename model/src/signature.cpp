#include "pneumo/model/signature.hpp"

#include <sys/stat.h>

#include <stdexcept>
#include <vector>

#include "json_fields.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/canonical_json.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/sha256.hpp"
#include "sodium_init.hpp"

namespace pneumo::model {
namespace {

constexpr const char* kAlgorithm = "ed25519";

std::string Base64(const unsigned char* data, std::size_t size) {
  std::string out(sodium_base64_encoded_len(size, sodium_base64_VARIANT_ORIGINAL), '\0');
  sodium_bin2base64(out.data(), out.size(), data, size, sodium_base64_VARIANT_ORIGINAL);
  out.resize(out.size() - 1);  // the terminating NUL
  return out;
}

// Exactly `size` bytes from base64 member `key` of `o`, or FormatError naming it.
std::vector<unsigned char> FromBase64(const detail::JsonObject& o, const char* key, std::size_t size) {
  const std::string text = o.String(key);
  std::vector<unsigned char> out(size + 1);
  std::size_t length = 0;
  const char* end = nullptr;
  const bool ok = sodium_base642bin(out.data(), out.size(), text.data(), text.size(), nullptr, &length,
                                    &end, sodium_base64_VARIANT_ORIGINAL) == 0 &&
                  end == text.data() + text.size() && length == size;
  if (!ok) o.Fail(key, "expected " + std::to_string(size) + " bytes in base64");
  out.resize(size);
  return out;
}

std::string KeyId(const unsigned char* public_key) {
  return Sha256Hex(std::string_view(reinterpret_cast<const char*>(public_key), 32)).substr(0, 16);
}

// The common part of both key files: schema, algorithm, key id.
detail::JsonObject KeyObject(const nlohmann::json& j, const std::string& path, const char* schema) {
  detail::JsonObject o(j, path, "");
  o.ExpectSchema(schema);
  if (o.String("algorithm") != kAlgorithm) o.Fail("algorithm", "expected \"ed25519\"");
  return o;
}

bool Exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

std::string WriteNewKeyPair(const std::string& prefix) {
  detail::InitSodium();
  const std::string pub_path = prefix + ".pub", key_path = prefix + ".key";
  for (const std::string& p : {pub_path, key_path})
    if (Exists(p)) throw std::runtime_error("cannot write '" + p + "': it exists (a key is never overwritten)");
  CheckWritable(key_path);
  unsigned char pk[crypto_sign_PUBLICKEYBYTES], sk[crypto_sign_SECRETKEYBYTES];
  crypto_sign_keypair(pk, sk);
  const std::string id = KeyId(pk);
  const nlohmann::json pub = {{"schema", "pneumo.public_key/1"}, {"algorithm", kAlgorithm},
                              {"key_id", id}, {"public_key_base64", Base64(pk, sizeof pk)}};
  const nlohmann::json key = {{"schema", "pneumo.secret_key/1"}, {"algorithm", kAlgorithm},
                              {"key_id", id}, {"secret_key_base64", Base64(sk, sizeof sk)}};
  // The secret first: a public key without its secret would be of no use.
  WriteFileAtomically(key_path, key.dump(2) + "\n", 0600);
  sodium_memzero(sk, sizeof sk);
  WriteFileAtomically(pub_path, pub.dump(2) + "\n");
  return id;
}

PublicKey ReadPublicKey(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  const detail::JsonObject o = KeyObject(j, path, "pneumo.public_key/1");
  PublicKey k;
  const std::vector<unsigned char> bytes = FromBase64(o, "public_key_base64", k.bytes.size());
  std::copy(bytes.begin(), bytes.end(), k.bytes.begin());
  k.key_id = KeyId(k.bytes.data());
  if (o.String("key_id") != k.key_id) o.Fail("key_id", "is not that of the public key (" + k.key_id + ")");
  return k;
}

SecretKey ReadSecretKey(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  const detail::JsonObject o = KeyObject(j, path, "pneumo.secret_key/1");
  SecretKey k;
  const std::vector<unsigned char> bytes = FromBase64(o, "secret_key_base64", k.bytes.size());
  std::copy(bytes.begin(), bytes.end(), k.bytes.begin());
  unsigned char pk[crypto_sign_PUBLICKEYBYTES];
  crypto_sign_ed25519_sk_to_pk(pk, k.bytes.data());
  k.key_id = KeyId(pk);
  if (o.String("key_id") != k.key_id) o.Fail("key_id", "is not that of the key (" + k.key_id + ")");
  return k;
}

PublicKey PublicKeyOf(const SecretKey& key) {
  PublicKey k{key.key_id, {}};
  crypto_sign_ed25519_sk_to_pk(k.bytes.data(), key.bytes.data());
  return k;
}

std::string SignedBytes(const nlohmann::json& file) {
  nlohmann::json rest = file;
  if (rest.is_object()) rest.erase("signature");
  return CanonicalJson(rest);
}

nlohmann::json SignatureBlock(const nlohmann::json& file, const SecretKey& key) {
  detail::InitSodium();
  const std::string bytes = SignedBytes(file);
  unsigned char sig[crypto_sign_BYTES];
  crypto_sign_detached(sig, nullptr, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                       key.bytes.data());
  return {{"algorithm", kAlgorithm}, {"key_id", key.key_id}, {"value_base64", Base64(sig, sizeof sig)}};
}

SignatureCheck VerifySignature(const nlohmann::json& file, const std::string& name, const PublicKey& key) {
  detail::InitSodium();
  if (!file.is_object() || !file.contains("signature"))
    return {false, name + ": not signed (no /signature block)"};
  std::vector<unsigned char> sig;
  std::string signer;
  try {
    const detail::JsonObject o(file.at("signature"), name, "/signature");
    if (o.String("algorithm") != kAlgorithm) o.Fail("algorithm", "expected \"ed25519\"");
    signer = o.String("key_id");
    sig = FromBase64(o, "value_base64", crypto_sign_BYTES);
  } catch (const FormatError& e) {
    return {false, e.what()};
  }
  if (signer != key.key_id)
    return {false, name + ": signed by key " + signer + ", not by the expected key " + key.key_id};
  const std::string bytes = SignedBytes(file);
  if (crypto_sign_verify_detached(sig.data(), reinterpret_cast<const unsigned char*>(bytes.data()),
                                  bytes.size(), key.bytes.data()) != 0)
    return {false, name + ": the signature by key " + key.key_id +
                       " does not match the file: it was edited after signing"};
  return {true, name + ": good signature by key " + key.key_id};
}

}  // namespace pneumo::model

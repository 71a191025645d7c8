// pneumo keygen / sign / verify: Ed25519 signatures embedded in gains files (model/signature.hpp),
// so that `pneumo-run --require-signature KEY.pub` runs only gains that key signed.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "verdicts.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/signature.hpp"

namespace pneumo::apps {
namespace {

struct SignArgs {
  std::string gains_path, key_path;
};

int RunKeygen(const std::string& prefix) {
  const std::string id = model::WriteNewKeyPair(prefix);
  std::printf("wrote %s.pub and %s.key (mode 0600, keep it secret): key %s\n", prefix.c_str(),
              prefix.c_str(), id.c_str());
  return 0;
}

int RunSign(const SignArgs& a) {
  const model::SecretKey key = model::ReadSecretKey(a.key_path);
  const nlohmann::json file = model::ReadJsonFile(a.gains_path);
  const model::Gains gains = model::GainsFromJson(file, a.gains_path);
  // A signature vouches for the whole file: never for blocks that describe other gains.
  for (const std::string& stale : StaleBlocks(gains, a.gains_path))
    throw std::runtime_error("not signed: " + stale);
  // Keep the file as it was (key order included) and add the block; check the result verifies
  // as written before it replaces the file.
  nlohmann::ordered_json out = nlohmann::ordered_json::parse(model::ReadWholeFile(a.gains_path));
  out["signature"] = nlohmann::ordered_json::parse(model::SignatureBlock(file, key).dump());
  const std::string text = out.dump(2) + "\n";
  const model::SignatureCheck check =
      model::VerifySignature(nlohmann::json::parse(text), a.gains_path, model::PublicKeyOf(key));
  if (!check.good) throw std::runtime_error("internal: the signed file does not verify: " + check.message);
  model::WriteFileAtomically(a.gains_path, text);
  std::printf("signed %s with key %s\n", a.gains_path.c_str(), key.key_id.c_str());
  return 0;
}

int RunVerify(const std::string& gains_path, const std::string& pub_path) {
  const model::PublicKey key = model::ReadPublicKey(pub_path);
  const model::SignatureCheck check = model::VerifySignature(model::ReadJsonFile(gains_path), gains_path, key);
  std::printf("%s\n", check.message.c_str());
  return check.good ? 0 : 1;
}

}  // namespace

Command AddKeygenCommand(CLI::App* app) {
  auto prefix = std::make_shared<std::string>();
  CLI::App* cmd = app->add_subcommand(
      "keygen",
      "Make an Ed25519 key pair for signing gains: OUT_PREFIX.pub (give it to the benches) and\n"
      "OUT_PREFIX.key (mode 0600: the signer's secret). Never overwrites a key. Example:\n"
      "  pneumo keygen ci");
  cmd->add_option("prefix", *prefix, "OUT_PREFIX of the two files")->required();
  return {cmd, [prefix] { return RunKeygen(*prefix); }};
}

Command AddSignCommand(CLI::App* app) {
  auto a = std::make_shared<SignArgs>();
  CLI::App* cmd = app->add_subcommand(
      "sign",
      "Sign a gains file in place: adds a /signature block (Ed25519 over the canonical bytes of\n"
      "the whole file without it). Refuses a file whose certificate or validation no longer binds\n"
      "its gains. Sign last: validating again changes the file. Example:\n"
      "  pneumo sign gains.json --key ci.key");
  cmd->add_option("gains", a->gains_path, "pneumo.gains/1 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--key", a->key_path, "pneumo.secret_key/1 (from pneumo keygen)")
      ->required()->check(CLI::ExistingFile);
  return {cmd, [a] { return RunSign(*a); }};
}

Command AddVerifyCommand(CLI::App* app) {
  auto a = std::make_shared<SignArgs>();
  CLI::App* cmd = app->add_subcommand(
      "verify",
      "Check a gains file's signature against a public key. Exit 0 when it is good, 1 when the\n"
      "file is unsigned, signed by another key, or edited after signing. Example:\n"
      "  pneumo verify gains.json --pub ci.pub");
  cmd->add_option("gains", a->gains_path, "pneumo.gains/1 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--pub", a->key_path, "pneumo.public_key/1 (from pneumo keygen)")
      ->required()->check(CLI::ExistingFile);
  return {cmd, [a] { return RunVerify(a->gains_path, a->key_path); }};
}

}  // namespace pneumo::apps

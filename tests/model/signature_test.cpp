// Ed25519 signatures embedded in gains files: a round trip, and every way a file can fail.
#include "pneumo/model/signature.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "support/gains_blocks.hpp"
#include "support/paper_model.hpp"
#include "support/test_dir.hpp"

namespace pneumo::model {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

nlohmann::json SignedGains(const SecretKey& key) {
  Gains g;
  g.controller = {.law = "twisting", .alpha_m = 20.0, .alpha_M = 80.0, .lambda_per_s = 30.0,
                  .sample_time_s = 0.004, .u_max_V = 10.0};
  g.model = test::PaperModel();
  nlohmann::json j = ToJson(test::WithBoundBlocks(g));
  j["signature"] = SignatureBlock(j, key);
  return j;
}

struct Keys {
  PublicKey pub;
  SecretKey key;
};

Keys MakeKeys(const std::filesystem::path& dir, const std::string& name) {
  const std::string prefix = (dir / name).string();
  const std::string id = WriteNewKeyPair(prefix);
  Keys k{ReadPublicKey(prefix + ".pub"), ReadSecretKey(prefix + ".key")};
  EXPECT_EQ(k.pub.key_id, id);
  EXPECT_EQ(k.key.key_id, id);
  return k;
}

TEST(Signature, KeygenWritesTheSecretReadableByItsOwnerOnlyAndNeverOverwrites) {
  const auto dir = test::FreshTestDir("pneumo_model");
  (void)MakeKeys(dir, "ci");
  struct stat st {};
  ASSERT_EQ(::stat((dir / "ci.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  try {
    (void)WriteNewKeyPair((dir / "ci").string());
    FAIL() << "overwrote a key";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ci.pub': it exists"));
  }
}

TEST(Signature, RoundTripsAndSurvivesPrettyPrinting) {
  const Keys k = MakeKeys(test::FreshTestDir("pneumo_model"), "ci");
  const nlohmann::json j = SignedGains(k.key);
  EXPECT_TRUE(VerifySignature(j, "gains.json", k.pub).good);
  const nlohmann::json reread = nlohmann::json::parse(j.dump(4));
  const SignatureCheck c = VerifySignature(reread, "gains.json", k.pub);
  EXPECT_TRUE(c.good);
  EXPECT_EQ(c.message, "gains.json: good signature by key " + k.pub.key_id);
}

TEST(Signature, AnyFieldEditedAfterSigningBreaksIt) {
  const Keys k = MakeKeys(test::FreshTestDir("pneumo_model"), "ci");
  const nlohmann::json j = SignedGains(k.key);
  for (const char* pointer : {"/controller/alpha_m", "/model/mechanics/mass_kg", "/validation/runs",
                              "/certificate/box_fraction", "/validation/binds/controller/alpha_m"}) {
    nlohmann::json edited = j;
    const nlohmann::json::json_pointer p(pointer);
    edited[p] = edited[p].is_number_unsigned() ? nlohmann::json(edited[p].get<std::uint64_t>() + 1)
                                               : nlohmann::json(edited[p].get<double>() * 1.5);
    const SignatureCheck c = VerifySignature(edited, "gains.json", k.pub);
    EXPECT_FALSE(c.good) << pointer;
    EXPECT_EQ(c.message, "gains.json: the signature by key " + k.pub.key_id +
                             " does not match the file: it was edited after signing")
        << pointer;
  }
  nlohmann::json added = j;
  added["note"] = "harmless?";
  EXPECT_FALSE(VerifySignature(added, "gains.json", k.pub).good) << "a new key is an edit too";
}

TEST(Signature, AnotherKeyOrNoSignatureIsRefused) {
  const auto dir = test::FreshTestDir("pneumo_model");
  const Keys ci = MakeKeys(dir, "ci"), other = MakeKeys(dir, "other");
  const nlohmann::json j = SignedGains(other.key);
  EXPECT_EQ(VerifySignature(j, "gains.json", ci.pub).message,
            "gains.json: signed by key " + other.pub.key_id + ", not by the expected key " + ci.pub.key_id);
  // Claiming the right key id does not help.
  nlohmann::json claimed = j;
  claimed["signature"]["key_id"] = ci.pub.key_id;
  EXPECT_THAT(VerifySignature(claimed, "gains.json", ci.pub).message, HasSubstr("does not match the file"));
  nlohmann::json unsigned_file = j;
  unsigned_file.erase("signature");
  EXPECT_EQ(VerifySignature(unsigned_file, "gains.json", ci.pub).message,
            "gains.json: not signed (no /signature block)");
  nlohmann::json garbled = j;
  garbled["signature"]["value_base64"] = "not base64!";
  EXPECT_EQ(VerifySignature(garbled, "gains.json", ci.pub).message,
            "gains.json: /signature/value_base64: expected 64 bytes in base64");
}

TEST(Signature, AMalformedKeyFileNamesItsField) {
  const auto dir = test::FreshTestDir("pneumo_model");
  (void)MakeKeys(dir, "ci");
  nlohmann::json pub = ReadJsonFile((dir / "ci.pub").string());
  pub["key_id"] = "0000000000000000";
  std::ofstream((dir / "bad.pub").string()) << pub.dump();
  try {
    (void)ReadPublicKey((dir / "bad.pub").string());
    FAIL() << "accepted";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), StartsWith((dir / "bad.pub").string() + ": /key_id: is not that of the public key"));
  }
}

}  // namespace
}  // namespace pneumo::model

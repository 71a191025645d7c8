// The typed readers of the certificate and validation blocks, and the binding that ties each
// block to the controller and model it checked.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/validation_block.hpp"
#include "support/gains_blocks.hpp"
#include "support/paper_model.hpp"
#include "support/test_dir.hpp"

namespace pneumo::model {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

Gains Plain() {
  Gains g;
  g.controller = {.law = "twisting", .alpha_m = 20.0, .alpha_M = 80.0, .lambda_per_s = 30.0,
                  .sample_time_s = 0.004, .u_max_V = 10.0};
  g.model = test::PaperModel();
  return g;
}

template <typename Read>
std::string ErrorOf(Read read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string CertificateError(const nlohmann::json& block) {
  return ErrorOf([&] { (void)CertificateFromJson(block, "gains.json"); });
}
std::string ValidationError(const nlohmann::json& block) {
  return ErrorOf([&] { (void)ValidationFromJson(block, "gains.json"); });
}

TEST(CertificateBlock, ReadsTheFieldsFormatsMdFixes) {
  const Gains g = Plain();
  const CertificateBlock c = CertificateFromJson(test::CertificateFor(g), "gains.json");
  EXPECT_TRUE(c.holds);
  EXPECT_EQ(c.box_fraction, 1.0);
  EXPECT_EQ(c.C.upper, 10.0);
  EXPECT_EQ(c.K_m.lower, 0.5);
  EXPECT_EQ(c.u_peak_V, 9.0);
  ASSERT_TRUE(c.binds.has_value());
  EXPECT_EQ(c.binds->sha256, BoundSha256(g));
}

TEST(CertificateBlock, AMissingBoxFractionIsAnErrorNotADefault) {
  nlohmann::json c = test::CertificateFor(Plain());
  c.erase("box_fraction");
  EXPECT_EQ(CertificateError(c), "gains.json: /certificate/box_fraction: missing required number");
}

TEST(CertificateBlock, NamesAWrongTypeAndANaN) {
  nlohmann::json c = test::CertificateFor(Plain());
  c["holds"] = "yes";
  EXPECT_THAT(CertificateError(c), StartsWith("gains.json: /certificate/holds: expected true or false, found string"));
  c = test::CertificateFor(Plain());
  c["box_fraction"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CertificateError(c), "gains.json: /certificate/box_fraction: expected a finite number");
  c = test::CertificateFor(Plain());
  c["conditions"]["u_peak_V"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CertificateError(c), "gains.json: /certificate/conditions/u_peak_V: expected a finite number");
  c = test::CertificateFor(Plain());
  c["box_fraction"] = -0.5;
  EXPECT_THAT(CertificateError(c), HasSubstr("/certificate/box_fraction: must be >= 0"));
  c = test::CertificateFor(Plain());
  c["K_M"].erase("upper");
  EXPECT_EQ(CertificateError(c), "gains.json: /certificate/K_M/upper: missing required number");
}

TEST(ValidationBlock, NamesAMissingFieldAWrongTypeAndANaN) {
  nlohmann::json v = test::ValidationFor(Plain());
  v.erase("passed");
  EXPECT_EQ(ValidationError(v), "gains.json: /validation/passed: missing required true or false");
  v = test::ValidationFor(Plain());
  v["runs"] = "10";
  EXPECT_THAT(ValidationError(v), StartsWith("gains.json: /validation/runs: expected a non-negative integer, found string"));
  v = test::ValidationFor(Plain());
  v["runs"] = -3;
  EXPECT_THAT(ValidationError(v), StartsWith("gains.json: /validation/runs: expected a non-negative integer"));
  v = test::ValidationFor(Plain());
  v["verdict"]["failure_probability_upper"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidationError(v), "gains.json: /validation/verdict/failure_probability_upper: expected a finite number");
}

TEST(ValidationBlock, RefusesABlockThatContradictsItself) {
  nlohmann::json v = test::ValidationFor(Plain());
  v["verdict"]["pass"] = false;
  EXPECT_THAT(ValidationError(v), HasSubstr("/validation/verdict/pass: differs from /validation/passed"));
}

TEST(GainsReader, RefusesTheForgedMinimalBlocksAtLoad) {
  nlohmann::json j = ToJson(Plain());
  j["certificate"] = {{"holds", true}};
  j["validation"] = {{"passed", true}};
  EXPECT_EQ(ErrorOf([&] { (void)GainsFromJson(j, "forged.json"); }),
            "forged.json: /certificate/method: missing required string");
  j["certificate"] = test::CertificateFor(Plain());
  EXPECT_EQ(ErrorOf([&] { (void)GainsFromJson(j, "forged.json"); }),
            "forged.json: /validation/plant: missing required string");
}

TEST(Binding, ReadsItsFieldsStrictly) {
  nlohmann::json c = test::CertificateFor(Plain());
  c["binds"]["sha256"] = "ABC";
  EXPECT_THAT(CertificateError(c), HasSubstr("/certificate/binds/sha256: expected 64 lowercase hex digits"));
  c = test::CertificateFor(Plain());
  c["binds"]["covers"] = {"controller"};
  EXPECT_THAT(CertificateError(c), HasSubstr("/certificate/binds/covers: expected [\"controller\", \"model\"]"));
}

TEST(Binding, TheBoundBytesAreTheControllerAndTheModelWithoutFitOrProvenance) {
  Gains g = Plain();
  g.model.fit = {{"rms", 1.0}};
  g.model.provenance = {{"sha256", "00"}};
  const std::string bytes = BoundBytes(g);
  // Written by hand from the rules (model/binding.hpp, canonical_json.hpp).
  EXPECT_THAT(bytes, StartsWith(R"({"controller":{"alpha_M":80,"alpha_m":20,"lambda_per_s":30,"law":"twisting",)"
                                R"("sample_time_s":0.0040000000000000001,"u_max_V":10},"model":{"exhaust_pressure_Pa":)"));
  EXPECT_THAT(bytes, HasSubstr(R"("schema":"pneumo.model/1")"));
  EXPECT_EQ(bytes.find("fit"), std::string::npos);
  EXPECT_EQ(bytes.find("provenance"), std::string::npos);
  g.model.fit = nullptr;
  EXPECT_EQ(BoundSha256(g), BoundSha256(Plain())) << "fit is not covered";
}

TEST(Binding, AnUntouchedFileBindsThroughWriteAndRead) {
  const auto path = test::FreshTestDir("pneumo_model") / "gains.json";
  WriteGains(path.string(), test::WithBoundBlocks(Plain()));
  const Gains back = ReadGains(path.string());
  EXPECT_EQ(BindingProblem(CertificateOf(back, "gains.json")->binds, back, "certificate"), "");
  EXPECT_EQ(BindingProblem(ValidationOf(back, "gains.json")->binds, back, "validation"), "");
}

TEST(Binding, SaysWhichSettingWasEditedAndBothHashes) {
  const Gains validated = Plain();
  const std::string bound = BoundSha256(validated);
  Gains g = test::WithBoundBlocks(validated);
  g.controller.alpha_m = 25.0;
  const std::string now = BoundSha256(g);
  EXPECT_EQ(BindingProblem(ValidationOf(g, "gains.json")->binds, g, "validation"),
            "/validation/binds: alpha_m was edited after validation (the block was computed for 20, the file "
            "has 25): the validation block binds sha256 " + bound + ", the gains hash to " + now);
  g = test::WithBoundBlocks(validated);
  g.controller.lambda_per_s = 31.0;
  EXPECT_THAT(BindingProblem(CertificateOf(g, "gains.json")->binds, g, "certificate"),
              StartsWith("/certificate/binds: lambda_per_s was edited after certification (the block was "
                         "computed for 30, the file has 31): the certificate block binds sha256 " + bound));
}

TEST(Binding, AModelParameterEditedIsCaughtToo) {
  Gains g = test::WithBoundBlocks(Plain());
  g.model.mechanics.mass_kg *= 1.01;
  EXPECT_THAT(BindingProblem(ValidationOf(g, "gains.json")->binds, g, "validation"),
              StartsWith("/validation/binds: the embedded model was edited after validation: the validation "
                         "block binds sha256 " + BoundSha256(Plain())));
  g = test::WithBoundBlocks(Plain());
  g.model.flow.P.phi_kg_per_s[0] = std::nextafter(g.model.flow.P.phi_kg_per_s[0], 1.0);  // one ulp
  EXPECT_NE(BindingProblem(CertificateOf(g, "gains.json")->binds, g, "certificate"), "");
}

TEST(Binding, AMissingBindingIsAProblem) {
  EXPECT_THAT(BindingProblem(std::nullopt, Plain(), "validation"),
              StartsWith("/validation/binds: missing: the block does not say which gains it was computed for"));
}

}  // namespace
}  // namespace pneumo::model

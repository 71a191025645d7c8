#include "pneumo/runtime/gains_gate.hpp"

#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

std::string Refusal(const model::Gains& g, double bench_sample_time_s = 0.004,
                    GateOptions options = {}) {
  try {
    (void)CheckGains(g, "gains.json", bench_sample_time_s, options);
  } catch (const model::FormatError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GainsGate, AcceptsCertifiedAndValidatedGains) {
  const GateResult r = CheckGains(test::CertifiedGains(), "gains.json", 0.004, {});
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.waived.empty());
}

TEST(GainsGate, RefusesAnotherSampleTimeNamingBoth) {
  const std::string what = Refusal(test::CertifiedGains(), 0.005);
  EXPECT_THAT(what, HasSubstr("gains.json: /controller/sample_time_s: 0.004 s"));
  EXPECT_THAT(what, HasSubstr("the bench samples every 0.005 s"));
}

TEST(GainsGate, AcceptsABenchPeriodWithinAFewPercent) {
  EXPECT_EQ(Refusal(test::CertifiedGains(), 0.004 * 1.03), "(accepted)");
  EXPECT_EQ(Refusal(test::CertifiedGains(), 0.004 * 0.97), "(accepted)");
  EXPECT_THAT(Refusal(test::CertifiedGains(), 0.004 * 1.08),
              HasSubstr("the bench samples every 0.00432 s (more than 5 % apart)"));
}

TEST(GainsGate, RefusesGainsWithoutACertificate) {
  model::Gains g = test::CertifiedGains();
  g.certificate = nullptr;
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /certificate: missing"));
}

TEST(GainsGate, RunsValidatedGainsWithoutAProofAndSaysSo) {
  model::Gains g = test::CertifiedGains();
  g.certificate["holds"] = false;  // tuned gains: shown to pass, proven nowhere
  const GateResult r = CheckGains(g, "gains.json", 0.004, {});
  EXPECT_TRUE(r.accepted);
  EXPECT_THAT(r.proof, HasSubstr("not proven"));
  g.certificate["holds"] = true;
  g.certificate["box_fraction"] = 0.25;
  EXPECT_THAT(CheckGains(g, "gains.json", 0.004, {}).proof, HasSubstr("proven by eq. 18 on 0.25"));
  g.certificate.erase("holds");
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /certificate/holds: missing"));
}

TEST(GainsGate, RefusesAFailedOrMissingValidation) {
  model::Gains g = test::CertifiedGains();
  g.validation["passed"] = false;
  g.validation["verdict"]["pass"] = false;
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /validation/passed is false"));
  g.validation = nullptr;
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /validation: missing"));
}

TEST(GainsGate, RefusesAnUnusableLawAndNonFiniteValues) {
  model::Gains g = test::CertifiedGains();
  g.controller.alpha_M = 10.0;  // below alpha_m
  EXPECT_THAT(Refusal(g), HasSubstr("/controller/alpha_M: the twisting law needs alpha_M > alpha_m"));
  g = test::CertifiedGains();
  g.controller.lambda_per_s = std::numeric_limits<double>::infinity();
  EXPECT_THAT(Refusal(g), HasSubstr("/controller/lambda_per_s: not a finite number"));
  g = test::CertifiedGains();
  g.model.flow.N.psi_pos_kg_per_s_V[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(Refusal(g), HasSubstr("/model/flow/N/psi_pos_kg_per_s_V/2: not a finite number"));
}

TEST(GainsGate, AllowUnverifiedLetsHandTunedGainsThroughAndSaysWhat) {
  const GateResult r =
      CheckGains(test::HandTunedGains(), "gains.json", 0.004, {.allow_unverified = true});
  EXPECT_FALSE(r.accepted);
  ASSERT_EQ(r.waived.size(), 2u);
  EXPECT_THAT(r.waived[0], HasSubstr("/certificate: missing"));
  // ...but not another sample time.
  EXPECT_THAT(Refusal(test::HandTunedGains(), 0.002, {.allow_unverified = true}),
              HasSubstr("/controller/sample_time_s"));
}

TEST(GainsGate, RefusesGainsEditedAfterCheckingAndSaysWhatWasEdited) {
  const std::string bound = model::BoundSha256(test::HandTunedGains());
  model::Gains g = test::CertifiedGains();
  g.controller.alpha_m = 25.0;
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /certificate/binds: alpha_m was edited after certification "
                                    "(the block was computed for 20, the file has 25): the certificate block "
                                    "binds sha256 " + bound + ", the gains hash to " + model::BoundSha256(g) +
                                    " (--allow-unverified runs it anyway)"));
  const GateResult r = CheckGains(g, "gains.json", 0.004, {.allow_unverified = true});
  EXPECT_FALSE(r.accepted);
  ASSERT_EQ(r.waived.size(), 2u);
  EXPECT_THAT(r.waived[1], HasSubstr("gains.json: /validation/binds: alpha_m was edited after validation"));
  EXPECT_THAT(r.waived[1], HasSubstr("the validation block binds sha256 " + bound));

  g = test::CertifiedGains();
  g.controller.lambda_per_s = 45.0;
  EXPECT_THAT(Refusal(g), HasSubstr("lambda_per_s was edited after certification"));
  g = test::CertifiedGains();
  g.model.mechanics.viscous_N_s_per_m += 1.0;
  EXPECT_THAT(Refusal(g), HasSubstr("/certificate/binds: the embedded model was edited after certification"));
  // Checked again for the edited gains, both blocks bind them: accepted.
  g = test::WithBoundBlocks(g);
  EXPECT_EQ(Refusal(g), "(accepted)");
}

TEST(GainsGate, RefusesBlocksThatBindNothingOrAnotherHash) {
  model::Gains g = test::CertifiedGains();
  g.validation.erase("binds");
  EXPECT_THAT(Refusal(g), HasSubstr("gains.json: /validation/binds: missing"));
  g = test::CertifiedGains();
  g.certificate["binds"]["sha256"] = std::string(64, '0');  // the record says the same gains
  EXPECT_THAT(Refusal(g), HasSubstr("/certificate/binds: the embedded model was edited after certification: "
                                    "the certificate block binds sha256 0000"));
}

TEST(GainsGate, TheForgedMinimalFileIsRefused) {
  const auto path = test::TestDir() / "forged.json";
  nlohmann::json j = model::ToJson(test::HandTunedGains());
  j["certificate"] = {{"holds", true}};
  j["validation"] = {{"passed", true}};
  std::ofstream(path) << j.dump();
  try {
    (void)CheckGains(model::ReadGains(path.string()), path.string(), {.allow_unverified = true});
    FAIL() << "accepted";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("forged.json: /certificate/method: missing required string"));
  }
}

TEST(GainsGate, TheReaderRefusesAnotherSchema) {
  const auto path = test::TestDir() / "gains.json";
  nlohmann::json j = model::ToJson(test::CertifiedGains());
  j["schema"] = "pneumo.gains/2";
  std::ofstream(path) << j.dump();
  try {
    (void)model::ReadGains(path.string());
    FAIL() << "accepted";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/schema"));
  }
}

}  // namespace
}  // namespace pneumo::runtime

// Monte Carlo validations end to end (few runs: the suite also runs under ASan): determinism
// across thread counts, a known-bad gain set failing, the hand-tuned gains as they really are,
// the worst-case search, the validation block round trip, JUnit.
#include "pneumo/validate/validation.hpp"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/binding.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/junit.hpp"
#include "pneumo/validate/metric_table.hpp"
#include "pneumo/validate/validation_json.hpp"
#include "support/gains_blocks.hpp"

namespace pneumo::validate {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const char* kHandTuned = PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json";

Scenario HandTuned() {
  Scenario s;
  s.gains = model::ReadGains(kHandTuned);
  s.trajectory = model::PaperTrajectory(s.gains.model.geometry.stroke_m);
  return s;
}

// A short trajectory (one 100 mm move) keeps the runs cheap.
model::Trajectory ShortMove() {
  using model::Segment;
  return model::Trajectory(-0.05, {{Segment::Kind::kHold, 0.2, 0.0},
                                   {Segment::Kind::kMove, 0.5, 0.05},
                                   {Segment::Kind::kHold, 0.6, 0.0}});
}

TEST(Validation, SameSeedGivesIdenticalResultsOnOneAndTwoThreads) {
  Scenario s = HandTuned();
  s.trajectory = ShortMove();
  ValidationOptions o;
  o.sampling = {.random_runs = 9, .seed = 42, .include_corners = false};
  o.threads = 1;
  const ValidationResult one = Validate(s, DefaultSpec(), o);
  o.threads = 2;
  const ValidationResult two = Validate(s, DefaultSpec(), o);
  ASSERT_EQ(one.monte_carlo.runs.size(), 10u);
  for (std::size_t i = 0; i < one.monte_carlo.runs.size(); ++i)
    EXPECT_EQ(MetricsJson(one.monte_carlo.runs[i].result), MetricsJson(two.monte_carlo.runs[i].result)) << i;
  nlohmann::json a = ValidationBlock(one, DefaultSpec(), "test"), b = ValidationBlock(two, DefaultSpec(), "test");
  EXPECT_EQ(a.at("threads"), 1);
  EXPECT_EQ(b.at("threads"), 2);
  a.erase("threads"), b.erase("threads");
  EXPECT_EQ(a, b);  // aggregates, worst runs, verdict: bit for bit
  // Another seed is another experiment.
  o.sampling.seed = 43;
  const ValidationResult other = Validate(s, DefaultSpec(), o);
  EXPECT_NE(SummaryOf(other.aggregates, "max_error_m").max, SummaryOf(one.aggregates, "max_error_m").max);
}

TEST(Validation, GainsFarBelowTheBoundsFailTheSpec) {
  // alpha_m = 1 m/s^3 cannot dominate the friction and flow uncertainty (C / K_m >> 1).
  Scenario s = HandTuned();
  s.gains.controller.alpha_m = 1.0;
  s.gains.controller.alpha_M = 4.0;
  ValidationOptions o;
  o.sampling = {.random_runs = 3, .seed = 1, .include_corners = false};
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  EXPECT_FALSE(r.verdict.pass);
  EXPECT_EQ(r.verdict.failures, r.verdict.runs);
  EXPECT_EQ(r.verdict.rules[0].rule.name, "max_tracking_error");
  EXPECT_EQ(r.verdict.rules[0].failures, r.verdict.runs);
  EXPECT_GT(SummaryOf(r.aggregates, "max_error_m").p50, 10e-3);
}

TEST(Validation, LambdaSoHighThatTheLawSaturatesFailsTheSaturationRule) {
  Scenario s = HandTuned();
  s.gains.controller.lambda_per_s = 1000.0;  // 68 % of the samples saturate at 27 kg
  ValidationOptions o;
  o.sampling = {.random_runs = 2, .seed = 1, .include_corners = false};
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  EXPECT_FALSE(r.verdict.pass);
  const auto& saturation = r.verdict.rules[3];
  ASSERT_EQ(saturation.rule.name, "saturation");
  EXPECT_EQ(saturation.failures, r.verdict.runs);
}

TEST(Validation, HandTunedGainsMeetTheSpecOnTheNominalPlantOnly) {
  // The truth about data/gains_hand_tuned.json on the default spec: on the nominal plant every
  // rule holds (u switches by several volts a sample, the twisting switch of v_c over B0, but
  // the carriage's vibration stays below 4.5 mm/s); Table I's corners break the tracking rules.
  Scenario s = HandTuned();
  ValidationOptions o;
  o.sampling = {.random_runs = 0, .seed = 1, .include_corners = false};
  const ValidationResult nominal = Validate(s, DefaultSpec(), o);
  ASSERT_EQ(nominal.monte_carlo.runs.size(), 1u);
  EXPECT_THAT(BrokenRules(DefaultSpec(), nominal.monte_carlo.runs[0].result), ::testing::IsEmpty());
  EXPECT_GT(nominal.monte_carlo.runs[0].result.metrics.du_rms_V, 1.0);
  EXPECT_EQ(nominal.verdict.failures, 0u);  // one run alone cannot bound the probability
  o.sampling.include_corners = true;
  const ValidationResult corners = Validate(s, DefaultSpec(), o);
  EXPECT_FALSE(corners.verdict.pass);
  EXPECT_GT(corners.verdict.rules[0].failures, 0u);  // max_tracking_error
}

TEST(Validation, GainsThreeTimesTooHighChatterAndFailTheVibrationRule) {
  // Tripling alpha_m and alpha_M triples the jerk switched each sample: the carriage vibrates.
  Scenario s = HandTuned();
  s.gains.controller.alpha_m *= 3.0;
  s.gains.controller.alpha_M *= 3.0;
  ValidationOptions o;
  o.sampling = {.random_runs = 0, .seed = 1, .include_corners = false};
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  ASSERT_EQ(r.verdict.rules[2].rule.name, "chattering");
  EXPECT_EQ(r.verdict.rules[2].failures, 1u);
  EXPECT_GT(r.monte_carlo.runs[0].result.metrics.vibration_rms_m_s, 4.5e-3);
  EXPECT_FALSE(r.verdict.pass);
}

TEST(Validation, WorstCaseSearchFindsAtLeastTheMonteCarloWorstWithinItsBudget) {
  Scenario s = HandTuned();
  s.trajectory = ShortMove();
  ValidationOptions o;
  o.sampling = {.random_runs = 4, .seed = 2, .include_corners = false};
  o.falsify_budget = 30;
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  ASSERT_TRUE(r.worst_case.has_value());
  EXPECT_LE(r.worst_case->simulations, 30u);
  EXPECT_GT(r.worst_case->simulations, 0u);
  EXPECT_GE(r.worst_case->result.metrics.max_error_m, SummaryOf(r.aggregates, "max_error_m").max);
  EXPECT_TRUE(model::Contains(s.box, r.worst_case->worst));
}

TEST(Validation, BlockRoundTripsThroughReadGainsAndLeavesTheRestAlone) {
  const fs::path dir = fs::temp_directory_path() / ("pneumo_validation_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "gains.json").string();
  nlohmann::json original = model::ReadJsonFile(kHandTuned);
  original["certificate"] = test::CertificateFor(model::GainsFromJson(original, kHandTuned), false);
  model::WriteJsonFile(path, original);

  Scenario s = HandTuned();
  s.trajectory = ShortMove();
  ValidationOptions o;
  o.sampling = {.random_runs = 2, .seed = 7, .include_corners = false};
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  const nlohmann::json block = ValidationBlock(r, DefaultSpec(), "test box");
  WriteValidationIntoGains(path, block);
  WriteValidationIntoGains(path, block);  // a second write replaces, never appends

  const model::Gains back = model::ReadGains(path);
  EXPECT_EQ(back.validation, block);
  EXPECT_EQ(back.validation.at("runs"), 3);
  EXPECT_EQ(back.validation.at("seed"), 7);
  EXPECT_EQ(back.validation.at("verdict").at("pass"), r.verdict.pass);
  EXPECT_EQ(back.validation.at("passed"), r.verdict.pass);  // the runtime gate reads this key
  // Bound to the gains it ran: the file's controller and model.
  EXPECT_EQ(back.validation.at("binds").at("sha256"), model::BoundSha256(back));
  EXPECT_EQ(back.certificate, original["certificate"]);
  nlohmann::json rewritten = model::ReadJsonFile(path);
  rewritten.erase("validation");
  original.erase("validation");
  EXPECT_EQ(rewritten, original);
  fs::remove_all(dir);
}

TEST(Validation, JUnitHasOneCasePerRuleAndNamesTheFailures) {
  Scenario s = HandTuned();
  s.gains.controller.alpha_m = 1.0;
  s.gains.controller.alpha_M = 4.0;
  s.trajectory = ShortMove();
  ValidationOptions o;
  o.sampling = {.random_runs = 1, .seed = 1, .include_corners = false};
  const ValidationResult r = Validate(s, DefaultSpec(), o);
  const std::string xml = JUnitXml(r, DefaultSpec(), "bad<gains>.json");
  std::size_t cases = 0;
  for (std::size_t at = xml.find("<testcase"); at != std::string::npos; at = xml.find("<testcase", at + 1)) ++cases;
  EXPECT_EQ(cases, DefaultSpec().rules.size() + 1);
  EXPECT_THAT(xml, HasSubstr("name=\"max_tracking_error\""));
  EXPECT_THAT(xml, HasSubstr("2 of 2 runs break max_error_m"));
  EXPECT_THAT(xml, HasSubstr("bad&lt;gains&gt;.json"));
}

// The file's failure count is 0 exactly when the verdict passes: a spec that tolerates the two
// failing runs passes, and its rule's case says what it tolerated; one fewer allowed, it fails.
TEST(Validation, JUnitFailsExactlyWhenTheVerdictFails) {
  Scenario s = HandTuned();
  s.gains.controller.alpha_m = 1.0;
  s.gains.controller.alpha_M = 4.0;
  s.trajectory = ShortMove();
  ValidationOptions o;
  o.sampling = {.random_runs = 1, .seed = 1, .include_corners = false};
  Spec spec = DefaultSpec();
  spec.max_failure_probability = 1.0;  // 2 runs cannot bound it below 1
  spec.max_failed_runs = 2;
  const ValidationResult tolerated = Validate(s, spec, o);
  ASSERT_TRUE(tolerated.verdict.pass);
  ASSERT_EQ(tolerated.verdict.failures, 2u);
  const std::string pass_xml = JUnitXml(tolerated, spec, "gains.json");
  EXPECT_THAT(pass_xml, HasSubstr("<testsuites name=\"pneumo validate\" tests=\"6\" failures=\"0\""));
  EXPECT_THAT(pass_xml, Not(HasSubstr("<failure")));
  EXPECT_THAT(pass_xml, HasSubstr("2 of 2 runs break max_error_m &lt;= 0.003 (worst"));
  EXPECT_THAT(pass_xml, HasSubstr("within what the spec tolerates (max_failed_runs 2"));

  spec.max_failed_runs = 1;
  const ValidationResult failed = Validate(s, spec, o);
  ASSERT_FALSE(failed.verdict.pass);
  const std::string fail_xml = JUnitXml(failed, spec, "gains.json");
  EXPECT_THAT(fail_xml, Not(HasSubstr("failures=\"0\"")));
  EXPECT_THAT(fail_xml, HasSubstr("<failure message=\"2 of 2 runs break max_error_m"));
  EXPECT_THAT(fail_xml, HasSubstr("<failure message=\"2 failing runs of 2"));
}

}  // namespace
}  // namespace pneumo::validate

// The spec file: the default in data/ is the built-in one, errors name the JSON path, the
// verdict counts failures and applies the bound.
#include "pneumo/validate/spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::validate {
namespace {

using ::testing::HasSubstr;

TEST(Spec, DefaultFileIsTheBuiltInSpec) {
  const Spec file = ReadSpec(PNEUMO_SOURCE_DIR "/data/spec_default.json");
  const Spec built_in = DefaultSpec();
  ASSERT_EQ(file.rules.size(), built_in.rules.size());
  for (std::size_t i = 0; i < file.rules.size(); ++i) {
    EXPECT_EQ(file.rules[i].name, built_in.rules[i].name);
    EXPECT_EQ(file.rules[i].metric, built_in.rules[i].metric);
    EXPECT_EQ(file.rules[i].max, built_in.rules[i].max);
    EXPECT_EQ(file.rules[i].min, built_in.rules[i].min);
  }
  EXPECT_EQ(file.sliding_band_m_s, built_in.sliding_band_m_s);
  EXPECT_EQ(file.max_failed_runs, built_in.max_failed_runs);
  EXPECT_EQ(file.max_failure_probability, built_in.max_failure_probability);
  EXPECT_EQ(file.confidence, built_in.confidence);
  EXPECT_EQ(file.fail_on_counterexample, built_in.fail_on_counterexample);
  // ToJson reads back as itself.
  const Spec again = SpecFromJson(ToJson(built_in), "again");
  EXPECT_EQ(ToJson(again), ToJson(built_in));
}

nlohmann::json Minimal() {
  return {{"schema", "pneumo.spec/1"}, {"rules", {{{"name", "e"}, {"metric", "max_error_m"}, {"max", 0.003}}}}};
}

TEST(Spec, ErrorsNameTheJsonPath) {
  nlohmann::json j = Minimal();
  j["rules"][0]["metric"] = "max_eror_m";
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(HasSubstr("s.json: /rules/0/metric: unknown metric \"max_eror_m\"")));
  j = Minimal();
  j["rules"][0]["maximum"] = 1;
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(HasSubstr("/rules/0/maximum: unknown key")));
  j = Minimal();
  j["rules"][0].erase("max");
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(HasSubstr("needs \"max\", \"min\"")));
  j = Minimal();
  j["schema"] = "pneumo.spec/2";
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(HasSubstr("/schema")));
  j = Minimal();
  j["verdict"] = {{"confidence", 1.5}};
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(HasSubstr("/verdict/confidence")));
}

// Found by fuzz/json_readers_fuzz (corpus: spec_max_failed_runs_1e300.json): the count was cast
// to size_t, undefined behaviour that UBSan's float-cast-overflow reports.
TEST(Spec, RefusesAFailedRunCountNoSizeHolds) {
  nlohmann::json j = Minimal();
  j["verdict"] = {{"max_failed_runs", 1e300}};
  EXPECT_THAT([&] { SpecFromJson(j, "s.json"); },
              ::testing::ThrowsMessage<model::FormatError>(
                  HasSubstr("s.json: /verdict/max_failed_runs: expected a count in [0, 10000000]")));
  j["verdict"] = {{"max_failed_runs", 3}};
  EXPECT_EQ(SpecFromJson(j, "s.json").max_failed_runs, 3u);
}

RunRecord MakeRun(std::size_t index, double max_error_m, double du_rms_V) {
  RunRecord r;
  r.sample.index = index;
  r.result.metrics.max_error_m = max_error_m;
  r.result.metrics.du_rms_V = du_rms_V;
  return r;
}

TEST(Spec, VerdictCountsFailingRunsAndBoundsTheirProbability) {
  Spec spec = SpecFromJson(Minimal(), "s");
  spec.rules.push_back({"chat", "du_rms_V", std::nullopt, 0.5, ""});
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < 100; ++i) runs.push_back(MakeRun(i, 0.001, 0.1));
  Verdict v = Judge(spec, runs);
  EXPECT_EQ(v.failures, 0u);
  EXPECT_NEAR(v.failure_probability_upper, 0.029513049607, 1e-9);
  EXPECT_FALSE(v.pass);  // 100 runs cannot show p <= 0.01
  EXPECT_THAT(v.reasons[0], HasSubstr("too few runs"));
  spec.max_failure_probability = 0.05;
  EXPECT_TRUE(Judge(spec, runs).pass);
  EXPECT_FALSE(Judge(spec, runs, /*counterexample=*/true).pass);

  runs[17] = MakeRun(17, 0.004, 0.1);
  runs[40] = MakeRun(40, 0.001, 0.9);
  runs[41] = MakeRun(41, 0.005, 0.7);
  v = Judge(spec, runs);
  EXPECT_FALSE(v.pass);
  EXPECT_EQ(v.failures, 3u);
  EXPECT_EQ(v.failing_indices, (std::vector<std::size_t>{17, 40, 41}));
  EXPECT_NEAR(v.failure_probability_upper, 0.07571079374983009, 1e-9);
  EXPECT_EQ(v.rules[0].failures, 2u);
  EXPECT_EQ(v.rules[0].worst_index, 41u);
  EXPECT_EQ(v.rules[1].failures, 2u);
  EXPECT_EQ(v.rules[1].worst_value, 0.9);
}

TEST(Spec, NonFiniteValuesFail) {
  const Spec spec = SpecFromJson(Minimal(), "s");
  EXPECT_FALSE(Passes(spec, MakeRun(0, std::nan(""), 0).result));
}

}  // namespace
}  // namespace pneumo::validate

// Reports: written with plots when gnuplot exists, and saying so (never silently) when it does
// not; a replayed sample writes its log and plots.
#include "pneumo/validate/report.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/validate/validation_json.hpp"

namespace pneumo::validate {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct ReportTest : ::testing::Test {
  void SetUp() override {
    dir = fs::temp_directory_path() / ("pneumo_report_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    scenario.gains = model::ReadGains(PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json");
    using model::Segment;
    scenario.trajectory = model::Trajectory(0.0, {{Segment::Kind::kHold, 0.1, 0.0},
                                                  {Segment::Kind::kMove, 0.3, 0.03},
                                                  {Segment::Kind::kHold, 0.6, 0.0}});
    ValidationOptions o;
    o.sampling = {.random_runs = 3, .seed = 1, .include_corners = false};
    o.keep_traces_below = 10;
    result.emplace(Validate(scenario, DefaultSpec(), o));
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  Scenario scenario;
  std::optional<ValidationResult> result;
};

TEST_F(ReportTest, SaysSoWhenGnuplotIsMissing) {
  ReportOptions options{.gains_path = "g.json", .box_source = "Table I", .gnuplot = "/nonexistent/gnuplot"};
  const ReportOutcome out = WriteReport(dir.string(), *result, DefaultSpec(), options);
  EXPECT_FALSE(out.plots_ok);
  EXPECT_THAT(out.plot_message, HasSubstr("gnuplot"));
  const std::string md = model::ReadWholeFile(out.markdown_path);
  EXPECT_THAT(md, HasSubstr("**No plots:**"));
  EXPECT_THAT(md, HasSubstr("**Verdict: FAIL**"));
  EXPECT_TRUE(fs::exists(dir / "plots.gp"));
  EXPECT_TRUE(fs::exists(dir / "envelope.dat"));
}

TEST_F(ReportTest, WritesThePlotsWithGnuplot) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  ReportOptions options{.gains_path = "g.json", .box_source = "Table I"};
  const ReportOutcome out = WriteReport(dir.string(), *result, DefaultSpec(), options);
  ASSERT_TRUE(out.plots_ok) << out.plot_message;
  EXPECT_EQ(out.pngs.size(), 5u);
  for (const std::string& png : out.pngs) EXPECT_GT(fs::file_size(dir / png), 1000u) << png;
  EXPECT_THAT(model::ReadWholeFile(out.markdown_path), HasSubstr("![tracking error](error_vs_time.png)"));
}

TEST_F(ReportTest, ReplayWritesALogWithTheReference) {
  Trace trace;
  const RunRecord run = ReplaySample(result->scenario, result->plan, 2, &trace);
  EXPECT_EQ(ValidationBlock(*result, DefaultSpec(), "").at("aggregates").size(), 11u);
  // The replayed run is the Monte Carlo's run, bit for bit.
  EXPECT_EQ(run.result.metrics.max_error_m, result->monte_carlo.runs[2].result.metrics.max_error_m);
  EXPECT_EQ(run.result.metrics.du_rms_V, result->monte_carlo.runs[2].result.metrics.du_rms_V);
  ReportOptions options{.gains_path = "g.json", .gnuplot = "/nonexistent/gnuplot"};
  WriteReplay(dir.string(), result->scenario, DefaultSpec(), run, trace, options);
  const model::RigLog log = model::ReadLog((dir / "sample_2.csv").string());
  EXPECT_EQ(log.size(), trace.t_s.size());
  EXPECT_EQ(log.y_ref_m.size(), log.size());
  EXPECT_THAT(model::ReadWholeFile((dir / "sample_2.md").string()), HasSubstr("No plots"));
}

}  // namespace
}  // namespace pneumo::validate

// Reports: written with plots when gnuplot exists, and saying so (never silently) when it does
// not; a replayed sample writes its log and plots. What the figures show is checked on the
// gnuplot script (the limits on scale, the +-u_max lines, file names as plain text), never on
// gnuplot's pixels.
#include "pneumo/validate/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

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

// The part of a gnuplot script that draws figure NAME: from its "# figure: NAME" line to the next.
std::string FigureSection(const std::string& script, const std::string& name) {
  const std::string open = "# figure: " + name + "\n";
  const std::size_t from = script.find(open);
  if (from == std::string::npos) return "";
  const std::size_t to = script.find("# figure: ", from + open.size());
  return script.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

// The first "set AXISrange [lo:hi]" of a section.
std::pair<double, double> FirstRange(const std::string& section, const std::string& axis) {
  const std::string key = "set " + axis + "range [";
  const std::size_t at = section.find(key);
  double lo = 0.0, hi = 0.0;
  if (at == std::string::npos || std::sscanf(section.c_str() + at + key.size(), "%lf:%lf", &lo, &hi) != 2)
    ADD_FAILURE() << "no " << key << " in\n" << section;
  return {lo, hi};
}

// The heights of the horizontal lines "set arrow N from graph 0, first Y to graph 1, first Y".
std::vector<double> HorizontalLines(const std::string& section) {
  std::vector<double> ys;
  std::istringstream in(section);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find("from graph 0, first ");
    double y1 = 0.0, y2 = 0.0;
    if (at != std::string::npos &&
        std::sscanf(line.c_str() + at, "from graph 0, first %lf to graph 1, first %lf", &y1, &y2) == 2 && y1 == y2)
      ys.push_back(y1);
  }
  return ys;
}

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

TEST_F(ReportTest, WritesEachFigureAsPngAndSvg) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  ReportOptions options{.gains_path = "g.json", .box_source = "Table I"};
  const ReportOutcome out = WriteReport(dir.string(), *result, DefaultSpec(), options);
  ASSERT_TRUE(out.plots_ok) << out.plot_message;
  const std::vector<std::string> figures = {"position_vs_time", "error_vs_time", "control_vs_time",
                                            "hist_max_error", "hist_chattering", "max_error_vs_mass"};
  ASSERT_EQ(out.pngs.size(), figures.size());
  ASSERT_EQ(out.svgs.size(), figures.size());
  const std::string md = model::ReadWholeFile(out.markdown_path);
  for (std::size_t i = 0; i < figures.size(); ++i) {
    EXPECT_EQ(out.pngs[i], figures[i] + ".png");
    EXPECT_EQ(out.svgs[i], figures[i] + ".svg");
    EXPECT_GT(fs::file_size(dir / out.pngs[i]), 1000u) << out.pngs[i];
    EXPECT_EQ(model::ReadWholeFile((dir / out.pngs[i]).string()).substr(1, 3), "PNG") << out.pngs[i];
    EXPECT_THAT(model::ReadWholeFile((dir / out.svgs[i]).string()), HasSubstr("<svg")) << out.svgs[i];
    EXPECT_THAT(md, HasSubstr("(" + figures[i] + ".png) ([SVG](" + figures[i] + ".svg))"));
  }
}

// The histogram's x range holds the spec limit and every run, whether the limit lies beyond the
// runs (the default spec) or among them; derived from the runs' metrics and the spec, not from
// the histogram's bins.
TEST_F(ReportTest, HistogramRangeHoldsTheSpecLimitAndTheRuns) {
  std::vector<double> max_error_mm;
  for (const RunRecord& run : result->monte_carlo.runs) max_error_mm.push_back(1e3 * run.result.metrics.max_error_m);
  const auto [lo, hi] = std::minmax_element(max_error_mm.begin(), max_error_mm.end());
  Spec tight = DefaultSpec();
  for (Rule& rule : tight.rules)
    if (rule.metric == "max_error_m") rule.max = 0.5 * *lo * 1e-3;  // below every run
  for (const Spec& spec : {DefaultSpec(), tight}) {
    double limit_mm = 0.0;
    for (const Rule& rule : spec.rules)
      if (rule.metric == "max_error_m") limit_mm = 1e3 * *rule.max;
    ASSERT_GT(limit_mm, 0.0);
    ReportOptions options{.gains_path = "g.json", .gnuplot = "/nonexistent/gnuplot"};
    WriteReport(dir.string(), *result, spec, options);
    const std::string script = model::ReadWholeFile((dir / "plots.gp").string());
    for (const char* figure : {"hist_max_error", "max_error_vs_mass"}) {
      const std::string section = FigureSection(script, figure);
      const auto [from, to] = FirstRange(section, figure == std::string("hist_max_error") ? "x" : "y");
      SCOPED_TRACE(std::string(figure) + ", limit " + std::to_string(limit_mm) + " mm");
      EXPECT_LT(from, limit_mm);
      EXPECT_GT(to, limit_mm);
      EXPECT_LE(from, *lo);
      EXPECT_GE(to, *hi);
      EXPECT_THAT(section, HasSubstr("spec limit"));
    }
    // The limit line itself, at the limit.
    char arrow[96];
    std::snprintf(arrow, sizeof arrow, "set arrow 1 from %.6g, graph 0 to %.6g, graph 1", limit_mm, limit_mm);
    EXPECT_THAT(FigureSection(script, "hist_max_error"), HasSubstr(arrow));
  }
}

// The control figure draws +-u_max of the gains (not a fixed 10 V), on scale, in both panels.
TEST_F(ReportTest, ControlFigureHasTheGainsUMaxLines) {
  Scenario narrow = scenario;
  narrow.gains.controller.u_max_V = 7.5;
  ValidationOptions o;
  o.sampling = {.random_runs = 1, .seed = 1, .include_corners = false};
  o.keep_traces_below = 10;
  const ValidationResult r = Validate(narrow, DefaultSpec(), o);
  ReportOptions options{.gains_path = "g.json", .gnuplot = "/nonexistent/gnuplot"};
  WriteReport(dir.string(), r, DefaultSpec(), options);
  Trace trace;
  const RunRecord run = ReplaySample(r.scenario, r.plan, 1, &trace);
  WriteReplay(dir.string(), r.scenario, DefaultSpec(), run, trace, options);
  for (const auto& [file, figure] : {std::pair{"plots.gp", "control_vs_time"}, {"sample_1.gp", "sample_1_control"}}) {
    SCOPED_TRACE(file);
    const std::string section = FigureSection(model::ReadWholeFile((dir / file).string()), figure);
    const std::vector<double> lines = HorizontalLines(section);
    // Set once per rendering (PNG, SVG) and never unset, so both panels draw them.
    EXPECT_EQ(std::count(lines.begin(), lines.end(), 7.5), 2) << section;
    EXPECT_EQ(std::count(lines.begin(), lines.end(), -7.5), 2) << section;
    EXPECT_EQ(lines.size(), 4u);
    EXPECT_THAT(section, ::testing::Not(HasSubstr("unset arrow")));
    const auto [from, to] = FirstRange(section, "y");
    EXPECT_LT(from, -7.5);
    EXPECT_GT(to, 7.5);
    EXPECT_THAT(section, HasSubstr("u_{max} = 7.5 V"));
    EXPECT_THAT(section, HasSubstr("with steps"));  // the zoomed panel: the zero-order hold
  }
}

// A file name in a title is plain text: with gnuplot's enhanced text, the _ of gains_hand_tuned
// would make "h" a subscript.
TEST_F(ReportTest, FileNamesInTitlesAreNoenhanced) {
  ReportOptions options{.gains_path = "data/gains_hand_tuned.json", .gnuplot = "/nonexistent/gnuplot"};
  WriteReport(dir.string(), *result, DefaultSpec(), options);
  Trace trace;
  const RunRecord run = ReplaySample(result->scenario, result->plan, 2, &trace);
  WriteReplay(dir.string(), result->scenario, DefaultSpec(), run, trace, options);
  for (const char* file : {"plots.gp", "sample_2.gp"}) {
    std::istringstream in(model::ReadWholeFile((dir / file).string()));
    int named = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.find("gains_hand_tuned") == std::string::npos) continue;
      ++named;
      EXPECT_THAT(line, HasSubstr("noenhanced")) << file;
    }
    // Every figure's title names the gains file, in each rendering.
    EXPECT_EQ(named, file == std::string("plots.gp") ? 12 : 6) << file;
  }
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

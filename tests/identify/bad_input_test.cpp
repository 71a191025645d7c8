// Bad input and degenerate data: each is a result (or, for a broken option precondition, an
// exception) with a message that says what is wrong; none is a crash or a silently bad model.
#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dataset.hpp"
#include "pneumo/identify/identify.hpp"
#include "support/paper_model.hpp"

namespace pneumo::identify {
namespace {

using ::testing::HasSubstr;

// 2 s at 4 ms around mid-pressure, with the given u and y signals.
template <typename U, typename Y>
NamedLog SyntheticLog(const std::string& name, U u_of_t, Y y_of_t) {
  NamedLog l{name, {}, ""};
  l.log.mass_kg = 32.0;
  l.log.supply_pressure_Pa = 7.0e5;
  l.log.sample_time_s = 0.004;
  for (int i = 0; i < 500; ++i) {
    const double t = 0.004 * i;
    l.log.t_s.push_back(t);
    l.log.u_V.push_back(u_of_t(t));
    l.log.p_P_Pa.push_back(4.0e5 + 1.0e4 * std::sin(3.0 * t));
    l.log.p_N_Pa.push_back(4.0e5 - 1.0e4 * std::sin(3.0 * t));
    l.log.y_m.push_back(y_of_t(t));
  }
  return l;
}

NamedLog MovingLog(const std::string& name) {
  return SyntheticLog(name, [](double t) { return 2.0 * std::sin(6.0 * t); },
                      [](double t) { return 0.1 * std::sin(6.0 * t); });
}

TEST(IdentifyBadInput, NoLogsIsInvalidInput) {
  const IdentifyResult r = Identify({}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.message, HasSubstr("no logs"));
  EXPECT_EQ(r.model.fit.at("status"), "invalid_input");
}

TEST(IdentifyBadInput, ConstantInputIsInsufficientExcitationNamingTheLog) {
  const NamedLog log = SyntheticLog(
      "still.csv", [](double) { return 1.5; }, [](double t) { return 0.1 * std::sin(6.0 * t); });
  const IdentifyResult r = Identify({log}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInsufficientExcitation);
  EXPECT_THAT(r.message, HasSubstr("log 'still.csv'"));
  EXPECT_THAT(r.message, HasSubstr("u is constant (1.5 V)"));
  EXPECT_THAT(r.message, HasSubstr("psi cannot be identified"));
}

TEST(IdentifyBadInput, NoMotionIsInsufficientExcitationNamingMassAndFriction) {
  const NamedLog log = SyntheticLog(
      "stuck.csv", [](double t) { return 2.0 * std::sin(6.0 * t); }, [](double) { return 0.0; });
  const IdentifyResult r = Identify({log}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInsufficientExcitation);
  EXPECT_THAT(r.message, HasSubstr("log 'stuck.csv': no motion: y spans 0 m"));
  EXPECT_THAT(r.message, HasSubstr("mass, viscous and dry friction cannot be identified"));
}

TEST(IdentifyBadInput, OneDegenerateLogAmongGoodOnesIsNamed) {
  const NamedLog still = SyntheticLog(
      "second.csv", [](double) { return 0.0; }, [](double) { return 0.0; });
  const IdentifyResult r =
      Identify({MovingLog("first.csv"), still}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInsufficientExcitation);
  EXPECT_THAT(r.message, HasSubstr("log 'second.csv'"));
}

TEST(IdentifyBadInput, TooShortLogIsInvalidInput) {
  NamedLog log = MovingLog("short.csv");
  for (auto* v : {&log.log.t_s, &log.log.u_V, &log.log.p_P_Pa, &log.log.p_N_Pa, &log.log.y_m})
    v->resize(20);
  const IdentifyResult r = Identify({log}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("log 'short.csv': only 20 samples; at least 50 are needed"));
}

TEST(IdentifyBadInput, SupplyPressureDifferentFromTheInitialModelIsInvalidInput) {
  NamedLog log = MovingLog("six_bar.csv");
  log.log.supply_pressure_Pa = 6.0e5;
  const IdentifyResult r = Identify({log}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("log 'six_bar.csv': supply_pressure_Pa 600000 differs"));
}

// 327 kPa written under p_P[Pa]: 327 Pa absolute, a tenth of a tenth of the exhaust. Refused
// before the fit (which failed inside Ceres, naming nothing), at the row's line: the data start
// on line 9, so row 12 is line 21.
TEST(IdentifyBadInput, APressureInKpaUnderAPaHeaderIsInvalidInputNamingLineColumnAndUnit) {
  NamedLog log = MovingLog("kpa.csv");
  log.log.exhaust_pressure_Pa = 1.0e5;
  log.log.first_data_line = 9;
  log.log.p_P_Pa[12] = 327.0;
  const IdentifyResult r = Identify({log}, test::PaperModel(), {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("kpa.csv:21: column 'p_P': 327 Pa (as read) is below a tenth of the "
                                   "exhaust pressure, 100000 Pa (the log's exhaust_pressure_Pa)"));
  EXPECT_THAT(r.message, HasSubstr("It reads as 327 kPa: is the column's unit in the header right?"));
}

// A whole column in bar under p_N[Pa] (4 bar read as 4 Pa), in a held-out log, with no
// exhaust_pressure_Pa of its own: the initial model's (1 bar) is the reference. Row 0, line 9.
TEST(IdentifyBadInput, AHeldOutLogWithPressuresInBarIsInvalidInputToo) {
  NamedLog held_out = MovingLog("bar.csv");
  held_out.log.first_data_line = 9;
  for (double& p : held_out.log.p_N_Pa) p /= 1e5;
  const IdentifyResult r =
      Identify({MovingLog("a.csv")}, test::PaperModel(), {}, IdentifyOptions{}, {held_out});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("bar.csv:9: column 'p_N': 4 Pa (as read) is below a tenth of the exhaust "
                                   "pressure, 100000 Pa (the initial model's, the log gives none)"));
  EXPECT_THAT(r.message, HasSubstr("It reads as 4 bar"));
}

// The bound itself: a tenth of the exhaust passes, anything below does not; a value that is
// no pressure in kPa, bar or MPa either asks about gauge pressure.
TEST(IdentifyBadInput, ChamberPressuresDownToATenthOfTheExhaustPass) {
  NamedLog log = MovingLog("low.csv");
  log.log.exhaust_pressure_Pa = 1.0e5;
  log.log.p_N_Pa[3] = 1.0e4;
  EXPECT_FALSE(detail::CheckPressuresAboveExhaust(log.log, log.name, test::PaperModel()));
  log.log.p_N_Pa[3] = 9.9e3;  // 9.9 kPa, 0.099 bar, 0.0099 MPa: none between 0.5 and 10.5 bar
  const auto problem = detail::CheckPressuresAboveExhaust(log.log, log.name, test::PaperModel());
  ASSERT_TRUE(problem);
  EXPECT_FALSE(problem->excitation);
  EXPECT_THAT(problem->message, HasSubstr("low.csv: column 'p_N': 9900 Pa (as read)"));
  EXPECT_THAT(problem->message, HasSubstr("the pressure absolute (not gauge)?"));
}

TEST(IdentifyBadInput, EmptyFlowFileIsInvalidInput) {
  const NamedFlow flow{"bench.csv", {}, FlowChamber::kP, ""};
  const IdentifyResult r =
      Identify({MovingLog("a.csv")}, test::PaperModel(), {flow}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("flow file 'bench.csv': no measurements"));
}

TEST(IdentifyBadInput, InitialModelWithoutDeadVolumeIsInvalidInput) {
  model::Model initial = test::PaperModel();
  initial.geometry.dead_volume_N_m3 = 0.0;
  const IdentifyResult r = Identify({MovingLog("a.csv")}, initial, {}, IdentifyOptions{});
  EXPECT_EQ(r.status, IdentifyStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("initial model: dead volumes must be positive"));
}

TEST(IdentifyBadInput, FlowFileNamingAnUnknownValveThrowsWithTheFileName) {
  model::FlowMeasurements flow;
  flow.metadata = {{"valve", "Q"}};
  try {
    (void)ChamberOfFlow(flow, "bench_Q.csv");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("bench_Q.csv: metadata 'valve: Q': expected P or N"));
  }
}

TEST(IdentifyBadInput, FlowDegreeOutOfRangeBreaksAPrecondition) {
  IdentifyOptions options;
  options.flow_degree = 7;
  try {
    (void)Identify({MovingLog("a.csv")}, test::PaperModel(), {}, options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("flow_degree in 0..5"));
  }
}

}  // namespace
}  // namespace pneumo::identify

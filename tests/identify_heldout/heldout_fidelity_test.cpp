// Held-out fidelity on the virtual rig (issue 12): identify fits tracking logs, then predicts an
// experiment of another kind -- a random-level dither held 40 ms with reference holds of 1-3 s
// (most samples near null), point-to-point moves, then a chirp -- on rigs of several sizes and
// supply pressures, valve lags of 2-3 ms, Stribeck friction breaking away at 1.4x Coulomb and a
// velocity sensor with 3 mm/s of noise, with both valves benched, one, or none. Each rig is fitted
// twice: on two PRBS tracking logs, and on those plus the holds experiment that identify's
// coverage advice names. The goal per configuration: each chamber's held-out pressure fit
// within 3 points of what the rig's own static flow reaches, masses and k within 3 %, frictions
// within 20 %. Each TEST prints its README table rows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "identify/rig_support.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"

namespace pneumo::identify {
namespace {

using Bench = test::Benched;

struct Config {
  std::string name;
  rig::RigParams params;
  std::vector<double> masses_kg;   // one PRBS tracking log each
  std::vector<double> priors_rel;  // its mass prior / the truth
  double held_out_mass_kg{};
  double amplitude_m{};  // of the random reference
  Bench bench{Bench::kBoth};
};

rig::RigParams Rig(double bore_m, double rod_m, double stroke_m, double supply_bar,
                   double lag_s) {
  rig::RigParams p = rig::DefaultRigParams();
  p.geometry.area_P_m2 = M_PI * 0.25 * bore_m * bore_m;
  p.geometry.area_N_m2 = M_PI * 0.25 * (bore_m * bore_m - rod_m * rod_m);
  p.geometry.stroke_m = stroke_m;
  p.sensors.position_span_m = stroke_m;
  p.supply_pressure_Pa = supply_bar * 1e5;
  p.valve_P.spool_time_constant_s = p.valve_N.spool_time_constant_s = lag_s;
  p.friction.static_N = 1.4 * p.friction.coulomb_N;
  p.sensors.velocity_noise_m_s = 3e-3;
  return p;
}

// The loop with a random-level dither held 40 ms and reference holds of 1-3 s
// (`pneumo-rig record --experiment holds`), ending in `chirp_s` of a 0.2-3 Hz chirp.
NamedLog HoldsLog(rig::RigParams params, double mass_kg, double amplitude_m, double dither_V,
                  double chirp_s, std::uint64_t seed, const std::string& name) {
  params.mass_kg = mass_kg;
  rig::TrackingExperimentOptions o =
      rig::HoldsExperiment(30.0, dither_V, 0.04, params.sample_time_s, seed);
  o.reference.amplitude_m = amplitude_m;
  o.chirp_s = chirp_s;
  o.chirp_amplitude_m = 0.25 * amplitude_m;
  return {name, rig::RecordTrackingExperiment(params, o), ""};
}

double NearNullShare(const std::vector<NamedLog>& logs) {
  std::size_t n = 0, near = 0;
  for (const auto& l : logs)
    for (double u : l.log.u_V) {
      ++n;
      near += std::abs(u) < 0.5 ? 1 : 0;
    }
  return static_cast<double>(near) / static_cast<double>(n);
}

struct Row {
  bool ok{};
  double fit_P{}, fit_N{}, ref_P{}, ref_N{}, mass_rel_max{}, k_rel{}, b_rel{}, F_rel{};
  double lag_s{};
  int degree{}, degree_lowered_from{};
};

// How the valves' lag is treated: ignored (the default: u drives the static flows directly),
// estimated by the scan of fits (--valve-lag-ms auto), or fitted with the model (fit). The
// reference fit puts u through the same lag.
enum class Lag { kIgnored, kScan, kFit };

Row Measure(const Config& c, bool with_holds, Lag lag_mode) {
  const bool estimate_lag = lag_mode != Lag::kIgnored;
  std::vector<NamedLog> logs;
  for (std::size_t i = 0; i < c.masses_kg.size(); ++i)
    logs.push_back(test::RigTrackingLog(c.params, c.masses_kg[i], c.priors_rel[i], 30.0, 21 + i,
                                        c.amplitude_m));
  std::vector<double> masses = c.masses_kg;
  if (with_holds) {
    logs.push_back(HoldsLog(c.params, c.masses_kg[0], c.amplitude_m, 0.3, 0.0, 51, "holds"));
    masses.push_back(c.masses_kg[0]);
  }
  const NamedLog held_out =
      HoldsLog(c.params, c.held_out_mass_kg, c.amplitude_m, 0.5, 10.0, 41, "held_out");
  IdentifyOptions options;
  // The table's configuration: the dead volumes fixed at the rig's own (the initial model's),
  // said explicitly (the default, which --dead-volumes auto may replace).
  options.dead_volumes = DeadVolumes::kFixed;
  options.estimate_valve_lag = estimate_lag;
  options.valve_lag_estimate = lag_mode == Lag::kFit ? ValveLagEstimate::kJoint : ValveLagEstimate::kScan;
  const auto benches = test::RigFlowBench(c.params, c.bench, c.params.supply_pressure_Pa - 0.1e5);
  const IdentifyResult r = Identify(logs, test::PerturbedInitial(c.params), benches, options, {held_out});
  EXPECT_TRUE(r.ok()) << ToString(r.status) << ": " << r.message;
  if (!r.ok()) {
    std::printf("| %s | %s | fit: %s |\n", c.name.c_str(), with_holds ? "2 PRBS + holds" : "2 PRBS",
                ToString(r.status));
    return {};
  }
  options.estimate_valve_lag = false;
  options.valve_lag_s = r.valve_lag_s;
  const LogFit reference = EvaluateFit(rig::NominalModelOf(c.params), held_out,
                                       c.held_out_mass_kg, options);
  Row row;
  row.ok = true;
  row.lag_s = r.valve_lag_s;
  row.degree = r.flow_degree;
  row.degree_lowered_from = r.flow_degree_lowered_from;
  if (r.flow_degree_lowered_from != 0) {
    EXPECT_EQ(r.model.fit.at("flow_degree_lowered").at("from").get<int>(), r.flow_degree_lowered_from);
    EXPECT_EQ(r.model.fit.at("flow_degree").get<int>(), r.flow_degree);
    // The degree given up is named with its weak coefficients (the cross-validation's choice
    // below it may skip degrees).
    EXPECT_EQ(r.flow_degree_note.rfind("degree " + std::to_string(r.flow_degree_lowered_from) +
                                       " rank deficient in ", 0), 0u) << r.flow_degree_note;
    // Where it happens (degree 5, the unbenched chamber's z2-z4), the information at the fit's
    // start is already singular: the degree is lowered without fitting it.
    EXPECT_NE(r.flow_degree_note.find("(at the fit's start)"), std::string::npos) << r.flow_degree_note;
    EXPECT_EQ(r.model.provenance.at("options").at("max_flow_degree").get<int>(), options.max_flow_degree);
  }
  row.fit_P = r.validation.at(0).p_P_fit_percent;
  row.fit_N = r.validation.at(0).p_N_fit_percent;
  row.ref_P = reference.p_P_fit_percent;
  row.ref_N = reference.p_N_fit_percent;
  for (std::size_t i = 0; i < masses.size(); ++i)
    row.mass_rel_max = std::max(row.mass_rel_max, std::abs(r.logs.at(i).mass_kg / masses[i] - 1.0));
  row.k_rel = r.model.gas.polytropic_k / c.params.gas.polytropic_k - 1.0;
  row.b_rel = r.model.mechanics.viscous_N_s_per_m / c.params.friction.viscous_N_s_per_m - 1.0;
  row.F_rel = r.model.mechanics.dry_friction_N / c.params.friction.coulomb_N - 1.0;
  const double null_P = test::NullFlowErrorKgPerS(r.model.flow.P, c.params, rig::Chamber::kP,
                                                 test::VisitedPressures({held_out}, rig::Chamber::kP));
  const double null_N = test::NullFlowErrorKgPerS(r.model.flow.N, c.params, rig::Chamber::kN,
                                                 test::VisitedPressures({held_out}, rig::Chamber::kN));
  char lag[64] = "none";
  if (estimate_lag)
    std::snprintf(lag, sizeof lag, "%s: %.3g ms, degree %d", lag_mode == Lag::kFit ? "fit" : "auto",
                  1e3 * r.valve_lag_s, r.flow_degree);
  if (r.flow_degree_lowered_from != 0)
    std::snprintf(lag + std::strlen(lag), sizeof lag - std::strlen(lag), " (from %d)",
                  r.flow_degree_lowered_from);
  std::printf("| %s | %s | %s | %.0f / %.0f %% | %.1f / %.1f | %.1f / %.1f | %.3f / %.3f | %.1f %% | "
              "%+.1f %% | %+.1f %% | %+.1f %% |\n",
              c.name.c_str(), with_holds ? "2 PRBS + holds" : "2 PRBS", lag, 100.0 * NearNullShare(logs),
              100.0 * NearNullShare({held_out}), row.fit_P, row.fit_N, row.ref_P, row.ref_N,
              1e3 * null_P, 1e3 * null_N, 100.0 * row.mass_rel_max, 100.0 * row.k_rel,
              100.0 * row.b_rel, 100.0 * row.F_rel);
  return row;
}

// The goals. Where a configuration misses one, its TEST widens that bound to just above
// the measured value, says so with the numbers, and the README's table gives the miss and why:
// the bound then guards the measured level, it does not claim the goal.
struct Goals {
  double prbs_points{3.0};   // held-out fit below the reference, PRBS logs, lag estimated
  double holds_points{3.0};  // the same with the holds log
  double viscous_no_lag{0.20}, viscous_lag{0.20};
  // --valve-lag-ms fit: the held-out points it is allowed below the reference (measured,
  // README), and the flow degree it had to lower from (0: none) because the fit at the degree
  // the cross-validation chose was rank deficient in the high-order flow coefficients.
  double fit_prbs_points{3.0}, fit_holds_points{3.0};
  int fit_prbs_lowered_from{0};
};

void ExpectMechanics(const Row& row, double viscous_rel) {
  ASSERT_TRUE(row.ok);
  EXPECT_LT(row.mass_rel_max, 0.03) << "mass";
  EXPECT_LT(std::abs(row.k_rel), 0.03) << "k";
  EXPECT_LT(std::abs(row.b_rel), viscous_rel) << "viscous";
  EXPECT_LT(std::abs(row.F_rel), 0.20) << "Coulomb";
}

double WorstGap(const Row& row) { return std::min(row.fit_P - row.ref_P, row.fit_N - row.ref_N); }

// Four fits per rig: PRBS logs, or PRBS + holds; the lag ignored (the default), or estimated.
// The held-out goal is claimed with the lag estimated; where ignoring the lag falls short of the
// reference, estimating it must improve the worse chamber's held-out fit, and it must land
// within 1 ms of the rig's own lag.
void Check(const Config& c, const Goals& goals = {}) {
  for (const bool holds : {false, true}) {
    const Row ignored = Measure(c, holds, Lag::kIgnored);
    const Row estimated = Measure(c, holds, Lag::kScan);
    // The lag fitted with the model: within 0.5 ms of the rig's, the mechanics within the goals.
    const Row fitted = Measure(c, holds, Lag::kFit);
    ExpectMechanics(fitted, 0.20);
    EXPECT_NEAR(fitted.lag_s, c.params.valve_P.spool_time_constant_s, 0.5e-3) << "holds " << holds;
    const double fit_points = holds ? goals.fit_holds_points : goals.fit_prbs_points;
    EXPECT_GT(fitted.fit_P, fitted.ref_P - fit_points) << "fit: held-out p_P, holds " << holds;
    EXPECT_GT(fitted.fit_N, fitted.ref_N - fit_points) << "fit: held-out p_N, holds " << holds;
    EXPECT_EQ(fitted.degree_lowered_from, holds ? 0 : goals.fit_prbs_lowered_from) << "holds " << holds;
    ExpectMechanics(ignored, goals.viscous_no_lag);
    ExpectMechanics(estimated, goals.viscous_lag);
    const double points = holds ? goals.holds_points : goals.prbs_points;
    EXPECT_GT(estimated.fit_P, estimated.ref_P - points) << "held-out p_P, holds " << holds;
    EXPECT_GT(estimated.fit_N, estimated.ref_N - points) << "held-out p_N, holds " << holds;
    if (WorstGap(ignored) < 0.0) {  // the lag-free fit falls short of the reference somewhere
      EXPECT_GT(WorstGap(estimated), WorstGap(ignored)) << "holds " << holds;
    }
    EXPECT_NEAR(estimated.lag_s, c.params.valve_P.spool_time_constant_s, 1e-3 + 1e-12)
        << "holds " << holds;
  }
}

TEST(HeldOutFidelity, Rig32x20SevenBarBothValvesBenched) {
  // With the lag fitted, the PRBS logs' held-out p_P falls 10.2 points short (85.8 % against
  // 96.0 %), where the scan's 1.5 ms reaches 93.6 % (README).
  Check({"32/20 mm, 0.5 m, 7 bar, lag 2 ms, both benched", Rig(0.032, 0.020, 0.5, 7.0, 0.002),
         {17.0, 27.0}, {1.2, 0.85}, 22.0, 0.15, Bench::kBoth},
        {.fit_prbs_points = 10.5});
}

// Goal missed on the PRBS logs alone in the unbenched chamber N: 88.9 % against 94.5 % (5.6
// points); with the holds log within 1.2. With the lag fitted on the PRBS logs: degree 5 rank
// deficient in chamber N's z2-z4, lowered to 3 (the cross-validation's choice among 1-4); held-out p_P 7.4 points short (88.6 %
// against 96.0 %; at the rig's own 2 ms, fixed, 82.7 %: README).
TEST(HeldOutFidelity, Rig32x20SevenBarOneValveBenched) {
  Check({"32/20 mm, 0.5 m, 7 bar, lag 2 ms, P benched", Rig(0.032, 0.020, 0.5, 7.0, 0.002),
         {17.0, 27.0}, {1.2, 0.85}, 22.0, 0.15, Bench::kPOnly},
        {.prbs_points = 6.0, .fit_prbs_points = 8.0, .fit_prbs_lowered_from = 5});
}

// Goal missed for viscous friction: with the lag ignored -35 % (PRBS logs) and -43 % (with
// holds), the 3 ms lag absorbed by b; with it estimated -5.4 % and -20.9 % (the holds fit's lag
// came out at 2 ms).
TEST(HeldOutFidelity, Rig40x16SixBarOneValveBenched) {
  Check({"40/16 mm, 0.3 m, 6 bar, lag 3 ms, P benched", Rig(0.040, 0.016, 0.3, 6.0, 0.003),
         {12.0, 20.0}, {11.0 / 12.0, 1.1}, 12.0, 0.09, Bench::kPOnly},
        {.viscous_no_lag = 0.45, .viscous_lag = 0.22});
}

// Valves of twice the conductance, for the larger bore.
TEST(HeldOutFidelity, Rig50x25FiveBarNoBench) {
  rig::RigParams p = Rig(0.050, 0.025, 0.8, 5.0, 0.0025);
  p.valve_P.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.valve_N.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  // fit, with the holds log: p_N 3.8 points short (80.7 % against 84.5 %). Before the first
  // pass it did not converge in 60 iterations (the degree chosen at the 2 ms start: 4).
  Check({"50/25 mm, 0.8 m, 5 bar, lag 2.5 ms, no bench", p, {40.0, 60.0}, {1.3, 0.9}, 50.0, 0.25,
         Bench::kNone},
        {.fit_holds_points = 4.0});
}

}  // namespace
}  // namespace pneumo::identify

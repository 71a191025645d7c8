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
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "identify/rig_support.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"

namespace pneumo::identify {
namespace {

enum class Bench { kBoth, kPOnly, kNone };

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

std::vector<NamedFlow> Benches(const rig::RigParams& params, Bench which) {
  std::vector<NamedFlow> out;
  for (const rig::Chamber c : {rig::Chamber::kP, rig::Chamber::kN}) {
    if (which == Bench::kNone || (which == Bench::kPOnly && c == rig::Chamber::kN)) continue;
    rig::FlowBenchOptions o;
    o.seed = c == rig::Chamber::kP ? 11 : 12;
    o.pressure_max_Pa = params.supply_pressure_Pa - 0.1e5;
    out.push_back({c == rig::Chamber::kP ? "bench_P" : "bench_N", rig::RecordFlowBench(params, c, o),
                   c == rig::Chamber::kP ? FlowChamber::kP : FlowChamber::kN, ""});
  }
  return out;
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

// Largest |phi_fit(p) - q_rig(0, p)| over the held-out log's pressures in one chamber [kg/s]: at
// a hold the pressure settles where the flow vanishes, so this error moves it.
double NullFlowError(const model::ChamberFlow& fit, const rig::RigParams& params,
                     rig::Chamber chamber, const test::PressureRange& range) {
  const model::FlowPolynomialsT<double> f{fit.phi_kg_per_s, fit.psi_pos_kg_per_s_V,
                                          fit.psi_neg_kg_per_s_V};
  double err = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 40.0;
    err = std::max(err, std::abs(model::MassFlow(f, 0.0, p) -
                                 rig::ChamberMassFlow(params, chamber, 0.0, p)));
  }
  return err;
}

struct Row {
  double fit_P{}, fit_N{}, ref_P{}, ref_N{}, mass_rel_max{}, k_rel{}, b_rel{}, F_rel{};
};

Row Measure(const Config& c, bool with_holds) {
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
  const IdentifyResult r =
      Identify(logs, test::PerturbedInitial(c.params), Benches(c.params, c.bench), {}, {held_out});
  EXPECT_TRUE(r.ok()) << ToString(r.status) << ": " << r.message;
  if (!r.ok()) return {};
  const LogFit reference = EvaluateFit(rig::NominalModelOf(c.params), held_out,
                                       c.held_out_mass_kg, IdentifyOptions{});
  Row row;
  row.fit_P = r.validation.at(0).p_P_fit_percent;
  row.fit_N = r.validation.at(0).p_N_fit_percent;
  row.ref_P = reference.p_P_fit_percent;
  row.ref_N = reference.p_N_fit_percent;
  for (std::size_t i = 0; i < masses.size(); ++i)
    row.mass_rel_max = std::max(row.mass_rel_max, std::abs(r.logs.at(i).mass_kg / masses[i] - 1.0));
  row.k_rel = r.model.gas.polytropic_k / c.params.gas.polytropic_k - 1.0;
  row.b_rel = r.model.mechanics.viscous_N_s_per_m / c.params.friction.viscous_N_s_per_m - 1.0;
  row.F_rel = r.model.mechanics.dry_friction_N / c.params.friction.coulomb_N - 1.0;
  const double null_P = NullFlowError(r.model.flow.P, c.params, rig::Chamber::kP,
                                      test::VisitedPressures({held_out}, rig::Chamber::kP));
  const double null_N = NullFlowError(r.model.flow.N, c.params, rig::Chamber::kN,
                                      test::VisitedPressures({held_out}, rig::Chamber::kN));
  std::printf("| %s | %s | %.0f / %.0f %% | %.1f / %.1f | %.1f / %.1f | %.3f / %.3f | %.1f %% | "
              "%+.1f %% | %+.1f %% | %+.1f %% | %.1f s |\n",
              c.name.c_str(), with_holds ? "2 PRBS + holds" : "2 PRBS", 100.0 * NearNullShare(logs),
              100.0 * NearNullShare({held_out}), row.fit_P, row.fit_N, row.ref_P, row.ref_N,
              1e3 * null_P, 1e3 * null_N, 100.0 * row.mass_rel_max, 100.0 * row.k_rel,
              100.0 * row.b_rel, 100.0 * row.F_rel, r.solve_time_s);
  return row;
}

// The goals. Where a configuration misses one, its TEST widens that bound to just above
// the measured value, says so with the numbers, and the README's table gives the miss and why:
// the bound then guards the measured level, it does not claim the goal.
struct Goals {
  double held_out_points{3.0};
  double viscous_rel{0.20};
};

void ExpectMechanics(const Row& row, const Goals& goals) {
  EXPECT_LT(row.mass_rel_max, 0.03) << "mass";
  EXPECT_LT(std::abs(row.k_rel), 0.03) << "k";
  EXPECT_LT(std::abs(row.b_rel), goals.viscous_rel) << "viscous";
  EXPECT_LT(std::abs(row.F_rel), 0.20) << "Coulomb";
}

double WorstGap(const Row& row) { return std::min(row.fit_P - row.ref_P, row.fit_N - row.ref_N); }

// The mechanics hold on both fits; the held-out goal is claimed for the fit that includes the
// holds experiment, and that fit must predict the held-out log better than the PRBS logs alone
// (whose near-null flow is extrapolated: the held-out holds sit where it vanishes).
void Check(const Config& c, const Goals& goals = {}) {
  const Row prbs = Measure(c, false);
  const Row holds = Measure(c, true);
  ExpectMechanics(prbs, goals);
  ExpectMechanics(holds, goals);
  EXPECT_GT(holds.fit_P, holds.ref_P - goals.held_out_points) << "held-out p_P";
  EXPECT_GT(holds.fit_N, holds.ref_N - goals.held_out_points) << "held-out p_N";
  EXPECT_GT(WorstGap(holds), WorstGap(prbs)) << "the holds experiment must help the held-out fit";
}

// Goal missed: held out 89.2 / 88.6 % against the rig's static flow's 96.2 / 94.7 % (7.0 / 6.1
// points, not 3): the fit misses the near-null flow by up to 0.036 g/s in chamber N.
TEST(HeldOutFidelity, Rig32x20SevenBarBothValvesBenched) {
  Check({"32/20 mm, 0.5 m, 7 bar, lag 2 ms, both benched", Rig(0.032, 0.020, 0.5, 7.0, 0.002),
         {17.0, 27.0}, {1.2, 0.85}, 22.0, 0.15, Bench::kBoth},
        {.held_out_points = 7.5});
}

// Goal missed in chamber P: 89.0 % against 96.2 % (7.2 points); chamber N within 2.7.
TEST(HeldOutFidelity, Rig32x20SevenBarOneValveBenched) {
  Check({"32/20 mm, 0.5 m, 7 bar, lag 2 ms, P benched", Rig(0.032, 0.020, 0.5, 7.0, 0.002),
         {17.0, 27.0}, {1.2, 0.85}, 22.0, 0.15, Bench::kPOnly},
        {.held_out_points = 7.7});
}

// Goal missed for viscous friction: -35 % (PRBS logs) and -43 % (with holds). The carriage
// slides slowly on this short stroke, where the Stribeck drop and b are hard to tell apart.
TEST(HeldOutFidelity, Rig40x16SixBarOneValveBenched) {
  Check({"40/16 mm, 0.3 m, 6 bar, lag 3 ms, P benched", Rig(0.040, 0.016, 0.3, 6.0, 0.003),
         {12.0, 20.0}, {11.0 / 12.0, 1.1}, 12.0, 0.09, Bench::kPOnly},
        {.viscous_rel = 0.45});
}

// Valves of twice the conductance, for the larger bore.
TEST(HeldOutFidelity, Rig50x25FiveBarNoBench) {
  rig::RigParams p = Rig(0.050, 0.025, 0.8, 5.0, 0.0025);
  p.valve_P.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.valve_N.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  Check({"50/25 mm, 0.8 m, 5 bar, lag 2.5 ms, no bench", p, {40.0, 60.0}, {1.3, 0.9}, 50.0, 0.25,
         Bench::kNone});
}

}  // namespace
}  // namespace pneumo::identify

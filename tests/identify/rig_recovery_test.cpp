// Parameter recovery on logs of the virtual rig, whose physics (ISO 6358 valves with spool lag,
// Stribeck friction, noisy quantized sensors) the model of eq. 1-4 cannot match exactly: the
// issue's tolerances against the rig's own parameters, from a first guess that is off and mass
// priors that are off. One identification per TEST: ctest runs each TEST in its own process, so
// a shared suite fixture would repeat the identification for every check anyway.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"
#include "rig_support.hpp"

namespace pneumo::identify {
namespace {

struct RigCase {
  rig::RigParams params;
  std::vector<NamedLog> logs;
  std::vector<double> true_mass_kg;
  NamedLog held_out;
  double held_out_mass_kg{};
  IdentifyResult result;
};

// The default rig (32/20 mm, 0.5 m): two 12 s logs at 17 and 37 kg with priors +20 % / -15 %,
// the flow bench of both valves, a held-out 8 s log at 27 kg.
std::unique_ptr<RigCase> DefaultRigCase() {
  auto c = std::make_unique<RigCase>();
  c->params = rig::DefaultRigParams();
  c->logs.push_back(test::RigTrackingLog(c->params, 17.0, 1.2, 12.0, 21));
  c->logs.push_back(test::RigTrackingLog(c->params, 37.0, 0.85, 12.0, 22));
  c->true_mass_kg = {17.0, 37.0};
  c->held_out_mass_kg = 27.0;
  c->held_out = test::RigTrackingLog(c->params, 27.0, 1.0, 8.0, 23);
  IdentifyOptions options;
  options.phi_bound = PhiBound::kAbsolute;  // the leakage bound checked below (the rest is the same)
  c->result = Identify(c->logs, test::PerturbedInitial(c->params), test::RigFlowBench(c->params),
                       options, {c->held_out});
  return c;
}

// A rig of another size: 50/25 mm bore/rod, 0.8 m stroke, 60 kg, valves of twice the
// conductance, dead volumes 3e-5 m^3; one 14 s log whose mass prior is 30 % high.
std::unique_ptr<RigCase> LargeRigCase() {
  auto c = std::make_unique<RigCase>();
  rig::RigParams& p = c->params;
  p = rig::DefaultRigParams();
  p.geometry.area_P_m2 = M_PI * 0.025 * 0.025;
  p.geometry.area_N_m2 = M_PI * (0.025 * 0.025 - 0.0125 * 0.0125);
  p.geometry.stroke_m = 0.8;
  p.geometry.dead_volume_P_m3 = p.geometry.dead_volume_N_m3 = 3.0e-5;
  p.valve_P.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.valve_N.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.friction = {.coulomb_N = 45.0, .static_N = 65.0, .stribeck_velocity_m_s = 0.02,
                .viscous_N_s_per_m = 120.0};
  p.sensors.position_span_m = 0.8;
  c->logs.push_back(test::RigTrackingLog(p, 60.0, 1.3, 14.0, 31, /*amplitude_m=*/0.3));
  c->true_mass_kg = {60.0};
  c->held_out_mass_kg = 60.0;
  c->held_out = test::RigTrackingLog(p, 60.0, 1.0, 6.0, 32, /*amplitude_m=*/0.3);
  IdentifyOptions options;
  options.phi_bound = PhiBound::kAbsolute;
  c->result = Identify(c->logs, test::PerturbedInitial(p), test::RigFlowBench(p), options,
                       {c->held_out});
  return c;
}

// Every claim of the issue on one case, each measured value printed.
void CheckRecovery(const RigCase& c, const char* tag) {
  const IdentifyResult& r = c.result;
  ASSERT_TRUE(r.ok()) << ToString(r.status) << ": " << r.message;
  std::printf("[%s] %s; %d iterations, %.2f s solve; CV RMS by degree:", tag, r.message.c_str(),
              r.iterations, r.solve_time_s);
  for (double rms : r.degree_cv_rms) std::printf(" %.5g", rms);
  std::printf("\n");

  ASSERT_EQ(r.logs.size(), c.true_mass_kg.size());
  for (std::size_t l = 0; l < c.true_mass_kg.size(); ++l) {
    const double rel = r.logs[l].mass_kg / c.true_mass_kg[l] - 1.0;
    std::printf("[%s] mass %zu: %.4g kg (rig %.4g, prior %.4g): %+.2f %%\n", tag, l,
                r.logs[l].mass_kg, c.true_mass_kg[l], r.logs[l].mass_prior_kg, 100.0 * rel);
    EXPECT_LT(std::abs(rel), 0.03) << "mass of " << c.logs[l].name;
  }

  const double k_rel = r.model.gas.polytropic_k / c.params.gas.polytropic_k - 1.0;
  std::printf("[%s] k %.5g (rig %.4g): %+.2f %%\n", tag, r.model.gas.polytropic_k,
              c.params.gas.polytropic_k, 100.0 * k_rel);
  EXPECT_LT(std::abs(k_rel), 0.03) << "polytropic k";

  const auto& m = r.model.mechanics;
  const double viscous = m.viscous_N_s_per_m / c.params.friction.viscous_N_s_per_m - 1.0;
  const double coulomb = m.dry_friction_N / c.params.friction.coulomb_N - 1.0;
  std::printf("[%s] b %.4g (rig %.4g): %+.1f %%; F_dry %.4g (rig Coulomb %.4g): %+.1f %%\n", tag,
              m.viscous_N_s_per_m, c.params.friction.viscous_N_s_per_m, 100.0 * viscous,
              m.dry_friction_N, c.params.friction.coulomb_N, 100.0 * coulomb);
  EXPECT_LT(std::abs(viscous), 0.20) << "viscous friction";
  EXPECT_LT(std::abs(coulomb), 0.20) << "Coulomb friction";

  // Over the visited pressures up to the supply pressure: above it (chamber N is compressed past
  // p_s when the carriage brakes) the rig's valve flows back into the supply, which the model's
  // form cannot represent (formats.md: psi > 0); that part is printed, not claimed.
  for (const rig::Chamber ch : {rig::Chamber::kP, rig::Chamber::kN}) {
    const test::PressureRange visited = test::VisitedPressures(c.logs, ch);
    test::PressureRange below_supply = visited;
    below_supply.hi_Pa = std::min(visited.hi_Pa, c.params.supply_pressure_Pa);
    const auto& flow = ch == rig::Chamber::kP ? r.model.flow.P : r.model.flow.N;
    const double err = test::StaticFlowError(flow, c.params, ch, below_supply);
    const double err_all = test::StaticFlowError(flow, c.params, ch, visited);
    const char name = ch == rig::Chamber::kP ? 'P' : 'N';
    std::printf("[%s] static flow %c: max error %.2f %% of max |q| over [%.3g, %.3g] bar "
                "(%.2f %% over all visited, to %.3g bar)\n",
                tag, name, 100.0 * err, below_supply.lo_Pa / 1e5, below_supply.hi_Pa / 1e5,
                100.0 * err_all, visited.hi_Pa / 1e5);
    EXPECT_LT(err, 0.05) << "static flow of chamber " << name;
  }

  // The box's dry friction must hold the rig's own Stribeck friction at the speeds the carriage
  // slides at (|v| > 1 cm/s), for at least 90 % of those samples: F_c + (F_s - F_c)
  // exp(-(v/v_s)^2) from the rig's parameters, against [F (1 - r), F (1 + r)].
  {
    const rig::FrictionParams& f = c.params.friction;
    const double F = m.dry_friction_N, rel = r.box.dry_friction_rel;
    std::size_t sliding = 0, covered = 0;
    for (const NamedLog& l : c.logs)
      for (double v : l.log.v_m_s) {
        if (std::abs(v) <= 0.01) continue;
        ++sliding;
        const double z = v / f.stribeck_velocity_m_s;
        const double rig_friction = f.coulomb_N + (f.static_N - f.coulomb_N) * std::exp(-z * z);
        covered += rig_friction >= F * (1.0 - rel) && rig_friction <= F * (1.0 + rel) ? 1 : 0;
      }
    const double fraction = static_cast<double>(covered) / static_cast<double>(sliding);
    std::printf("[%s] box dry friction +-%.1f %% around %.4g N holds the rig's sliding friction on "
                "%.1f %% of %zu sliding samples\n",
                tag, 100.0 * rel, F, 100.0 * fraction, sliding);
    EXPECT_GT(fraction, 0.90) << "box dry_friction_rel " << rel;
  }

  // The box's leakage bound (--phi-bound absolute, from the benches: their largest error plus
  // the interpolation margin) must hold the rig's true leakage q(0, p) at every one of 41
  // pressures the logs visit within the benches' range (1.1-6.9 bar):
  // |phi(p) - q_rig(0, p)| <= phi_rel |phi(p)| + phi_abs.
  for (const rig::Chamber ch : {rig::Chamber::kP, rig::Chamber::kN}) {
    test::PressureRange range = test::VisitedPressures(c.logs, ch);
    const rig::FlowBenchOptions bench;
    range.lo_Pa = std::max(range.lo_Pa, bench.pressure_min_Pa);
    range.hi_Pa = std::min(range.hi_Pa, bench.pressure_max_Pa);
    const auto& phi = (ch == rig::Chamber::kP ? r.model.flow.P : r.model.flow.N).phi_kg_per_s;
    int covered = 0;
    double worst = 0.0;
    for (int i = 0; i <= 40; ++i) {
      const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 40.0;
      const double fitted = model::EvaluatePolynomial(std::span<const double>(phi), p);
      const double err = std::abs(fitted - rig::ChamberMassFlow(c.params, ch, 0.0, p));
      worst = std::max(worst, err);
      covered += err <= r.box.phi_rel * std::abs(fitted) + r.box.phi_abs_kg_per_s ? 1 : 0;
    }
    std::printf("[%s] leakage %c: box phi %.3f + %.3g g/s, worst error %.3g g/s, held on %d of 41\n",
                tag, ch == rig::Chamber::kP ? 'P' : 'N', r.box.phi_rel, 1e3 * r.box.phi_abs_kg_per_s,
                1e3 * worst, covered);
    EXPECT_EQ(covered, 41) << "phi bound of chamber " << (ch == rig::Chamber::kP ? 'P' : 'N');
  }

  // The data-derived friction rate must hold how fast the rig's own sliding friction changes along
  // its motion: d/dt [(F_s - F_c) exp(-(v/v_s)^2)] = (F_s - F_c) (-2 z exp(-z^2)) / v_s dv/dt,
  // z = v/v_s, with dv/dt from the log's velocity over +-5 samples, at the sliding samples
  // (|v| > 1 cm/s): at least its 95 % quantile, at most 4x its maximum (not a default).
  {
    const rig::FrictionParams& f = c.params.friction;
    std::vector<double> rates;
    for (const NamedLog& l : c.logs) {
      const auto& v = l.log.v_m_s;
      for (std::size_t i = 5; i + 5 < v.size(); ++i) {
        if (std::abs(v[i]) <= 0.01) continue;
        const double a = (v[i + 5] - v[i - 5]) / (l.log.t_s[i + 5] - l.log.t_s[i - 5]);
        const double z = v[i] / f.stribeck_velocity_m_s;
        rates.push_back((f.static_N - f.coulomb_N) * 2.0 * std::abs(z) * std::exp(-z * z) /
                        f.stribeck_velocity_m_s * std::abs(a));
      }
    }
    std::sort(rates.begin(), rates.end());
    const double q95 = rates[rates.size() * 95 / 100], max = rates.back();
    const auto& fr = r.friction_rate;
    std::printf("[%s] friction rate %.4g N/s (F_c %.4g N, drop %.3g N, v_s %.3g m/s, |a| %.3g m/s^2);"
                " rig's sliding rate: 95 %% %.4g, max %.4g N/s\n", tag, fr.rate_N_per_s,
                fr.coulomb_N, fr.stribeck_drop_N, fr.stribeck_velocity_m_s, fr.acceleration_m_s2, q95, max);
    EXPECT_GT(fr.samples, 0u);
    EXPECT_GE(fr.rate_N_per_s, q95);
    EXPECT_LE(fr.rate_N_per_s, 4.0 * max);
    // And it is the box's, which synthesize's certificate bounds |dF_f/dt| by.
    EXPECT_EQ(r.box.dry_friction_rate_N_per_s, fr.rate_N_per_s);
  }

  // Held out: against the rig's datasheet model (its true k, Coulomb and viscous friction,
  // degree-5 fits of the true static flow) on the same log with the true mass.
  ASSERT_EQ(r.validation.size(), 1u);
  const LogFit& fit = r.validation[0];
  const LogFit reference = EvaluateFit(rig::NominalModelOf(c.params), c.held_out,
                                       c.held_out_mass_kg, IdentifyOptions{});
  std::printf("[%s] held out p_P / p_N fit %%: identified %.2f / %.2f, rig's static flow %.2f / "
              "%.2f; y 0.2 s ahead %.2f / %.2f; mass %.4g (rig %.4g)\n",
              tag, fit.p_P_fit_percent, fit.p_N_fit_percent, reference.p_P_fit_percent,
              reference.p_N_fit_percent, fit.position_fit_percent, reference.position_fit_percent,
              fit.mass_kg, c.held_out_mass_kg);
  EXPECT_GT(fit.p_P_fit_percent, reference.p_P_fit_percent - 3.0);
  EXPECT_GT(fit.p_N_fit_percent, reference.p_N_fit_percent - 3.0);
}

// Every claim, both chambers' static flow included. Measured: chamber N within 2.6 % (32/20 mm)
// and 2.1 % (50/25 mm) of max |q| below supply, degree 5 chosen. It was 10-19 % while the degree
// was cross-validated on folds fitted without the bench (their flows extrapolated freely and the
// score favoured degree 3) and the bench was weighted by a guessed 1 % instead of its own scatter.
TEST(IdentifyVirtualRig, RecoversMassKFrictionAndStaticFlowWithinTheIssuesTolerances) {
  CheckRecovery(*DefaultRigCase(), "32/20 mm rig");
}

TEST(IdentifyVirtualRig, RecoversALargerRigFromItsOwnDataWithAMassPriorThirtyPercentOff) {
  CheckRecovery(*LargeRigCase(), "50/25 mm rig");
}

// Without a flow bench the box comes from the logs alone, and must still hold the fit's real
// flow error: at the pressures the logs visit (below supply) and |w| of 0.2, 0.5, 1 x u_max, the
// rig's true static flow differs from the fitted one by at most phi_rel |phi| + phi_abs +
// psi_rel |psi w| on at least 90 % of the points (a box of zeros once came out here); and at
// w = 0, where only the leakage bound counts, so does the absolute bound (--phi-bound absolute).
// The relative default applies phi_rel to |phi(p)|, nothing where phi crosses zero: its share
// at null is printed, not asserted (README, identify).
TEST(IdentifyVirtualRig, BoxFromLogsAloneHoldsTheFitsFlowError) {
  const rig::RigParams params = rig::DefaultRigParams();
  const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 17.0, 1.1, 15.0, 2),
                                      test::RigTrackingLog(params, 27.0, 0.9, 20.0, 1)};
  for (const PhiBound bound : {PhiBound::kAbsolute, PhiBound::kRelative}) {
    IdentifyOptions options;
    options.phi_bound = bound;
    const IdentifyResult r = Identify(logs, test::PerturbedInitial(params), {}, options);
    ASSERT_TRUE(r.ok()) << r.message;
    std::size_t points[2] = {0, 0}, covered[2] = {0, 0};  // [0]: |w| >= 0.2 u_max, [1]: w = 0
    for (const rig::Chamber ch : {rig::Chamber::kP, rig::Chamber::kN}) {
      const auto& fit = ch == rig::Chamber::kP ? r.model.flow.P : r.model.flow.N;
      const model::FlowPolynomialsT<double> f{fit.phi_kg_per_s, fit.psi_pos_kg_per_s_V,
                                              fit.psi_neg_kg_per_s_V};
      test::PressureRange range = test::VisitedPressures(logs, ch);
      range.hi_Pa = std::min(range.hi_Pa, params.supply_pressure_Pa);
      const double u_max = rig::ValveOf(params, ch).u_max_V;
      for (double w_rel : {-1.0, -0.5, -0.2, 0.0, 0.2, 0.5, 1.0})
        for (int i = 0; i <= 20; ++i) {
          const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 20.0, w = w_rel * u_max;
          const double err = std::abs(model::MassFlow(f, w, p) - rig::ChamberMassFlow(params, ch, w, p));
          const double allowed = r.box.phi_rel * std::abs(model::EvaluatePolynomial(f.phi, p)) +
                                 r.box.phi_abs_kg_per_s +
                                 r.box.psi_rel * std::abs(model::FlowGain(f, w, p) * w);
          const int k = w_rel == 0.0 ? 1 : 0;
          ++points[k];
          covered[k] += err <= allowed ? 1 : 0;
        }
    }
    const double flow = static_cast<double>(covered[0]) / static_cast<double>(points[0]);
    const double null = static_cast<double>(covered[1]) / static_cast<double>(points[1]);
    std::printf("[%s] box phi %.3f + %.3g g/s psi %.3f holds the fitted flow's error on %.1f %% of %zu "
                "points at |w| >= 0.2 u_max, %zu of %zu at w = 0\n", ToString(bound), r.box.phi_rel,
                1e3 * r.box.phi_abs_kg_per_s, r.box.psi_rel, 100.0 * flow, points[0], covered[1], points[1]);
    EXPECT_GT(flow, 0.90) << ToString(bound);
    if (bound == PhiBound::kAbsolute) {
      EXPECT_GT(null, 0.90);
    }
  }
}

// Near-null flow error of a chamber: max over the range of |phi_fit(p) - q_rig(0, p)|, relative to
// the rig's largest |q(w, p)| there (StaticFlowError's scale).
double NullFlowError(const model::ChamberFlow& fit, const rig::RigParams& params, rig::Chamber ch,
                     const test::PressureRange& range) {
  const double u_max = rig::ValveOf(params, ch).u_max_V;
  double scale = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 40.0;
    for (double w : {-u_max, u_max}) scale = std::max(scale, std::abs(rig::ChamberMassFlow(params, ch, w, p)));
  }
  return test::NullFlowErrorKgPerS(fit, params, ch, range) / scale;
}

// Two servodistributors of one type differ a little (the default rig's N valve has 4 % less
// conductance and b = 0.32 against 0.30): with only valve P benched, tying chamber N's flows to
// P's bench within 5 % (valve_prior_rel) brings N's static flow (RMS over the visited pressures and seven
// inputs) and its near-null flow closer to the rig's truth than the logs alone give.
TEST(IdentifyVirtualRig, TheBenchedValveHelpsTheUnbenchedChamber) {
  const rig::RigParams params = rig::DefaultRigParams();
  const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 17.0, 1.1, 20.0, 2),
                                      test::RigTrackingLog(params, 27.0, 0.9, 20.0, 1)};
  std::vector<NamedFlow> bench_P = test::RigFlowBench(params);
  bench_P.resize(1);
  ASSERT_EQ(bench_P[0].chamber, FlowChamber::kP);
  const IdentifyOptions alone;  // the default: no tie
  ASSERT_EQ(alone.valve_prior_rel, 0.0);
  IdentifyOptions tied;
  tied.valve_prior_rel = 0.05;  // --valve-prior 0.05
  const IdentifyResult a = Identify(logs, test::PerturbedInitial(params), bench_P, alone);
  const IdentifyResult t = Identify(logs, test::PerturbedInitial(params), bench_P, tied);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(t.ok()) << t.message;
  test::PressureRange range = test::VisitedPressures(logs, rig::Chamber::kN);
  range.hi_Pa = std::min(range.hi_Pa, params.supply_pressure_Pa);
  const auto N = rig::Chamber::kN;
  const double rms_alone = test::StaticFlowRmsError(a.model.flow.N, params, N, range);
  const double rms_tied = test::StaticFlowRmsError(t.model.flow.N, params, N, range);
  const double null_alone = NullFlowError(a.model.flow.N, params, N, range);
  const double null_tied = NullFlowError(t.model.flow.N, params, N, range);
  std::printf("chamber N (unbenched), of its peak flow: static RMS %.2f %% alone, %.2f %% tied to P's "
              "bench; near null %.2f %% -> %.2f %%; worst point %.1f %% -> %.1f %%\n",
              100 * rms_alone, 100 * rms_tied, 100 * null_alone, 100 * null_tied,
              100 * test::StaticFlowError(a.model.flow.N, params, N, range),
              100 * test::StaticFlowError(t.model.flow.N, params, N, range));
  EXPECT_LT(rms_tied, rms_alone);
  EXPECT_LT(null_tied, 0.5 * null_alone);
}

}  // namespace
}  // namespace pneumo::identify

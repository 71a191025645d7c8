// Experiments: the random reference, the tracking log, the flow bench, the datasheet model.
#include "pneumo/rig/experiments.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/log_io.hpp"

namespace pneumo::rig {
namespace {

std::string MetadataValue(const std::vector<std::pair<std::string, std::string>>& metadata,
                          const std::string& key) {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return "<absent>";
}

TEST(RandomReference, MovesStayWithinAmplitudeDurationsAndPeakSpeed) {
  const RandomReferenceOptions o;
  const model::Trajectory r = RandomReference(o, 5);
  EXPECT_GE(r.duration_s(), o.duration_s);
  const auto& segments = r.segments();
  for (std::size_t i = 1; i < segments.size(); ++i) {
    const model::Segment& s = segments[i];
    if (s.kind == model::Segment::Kind::kHold) {
      EXPECT_GE(s.duration_s, 0.2);
      EXPECT_LE(s.duration_s, 1.0);
    } else {
      EXPECT_LE(std::abs(s.to_m), 0.2);
      EXPECT_GE(s.duration_s, 0.4);
      const double distance = std::abs(s.to_m - r.start_m(i));
      // Quintic peak speed 15 D / (8 T); a move longer than 2 s was stretched to exactly 0.6.
      EXPECT_LE(15.0 * distance / (8.0 * s.duration_s), 0.6 + 1e-12);
      if (s.duration_s > 2.0) {
        EXPECT_NEAR(15.0 * distance / (8.0 * s.duration_s), 0.6, 1e-12);
      }
    }
  }
}

TEST(TrackingExperiment, LogRoundTripsThroughReadLog) {
  RigParams params = DefaultRigParams();
  params.mass_kg = 17.0;
  TrackingExperimentOptions options;
  options.duration_s = 3.0;
  options.seed = 4;
  const model::RigLog log = RecordTrackingExperiment(params, options);
  ASSERT_EQ(log.size(), 750u);  // 3 s / 4 ms
  const std::string path = ::testing::TempDir() + "/rig_tracking_roundtrip.csv";
  model::WriteLog(path, log);
  const model::RigLog back = model::ReadLog(path);
  ASSERT_EQ(back.size(), log.size());
  EXPECT_EQ(back.t_s, log.t_s);
  EXPECT_EQ(back.u_V, log.u_V);
  EXPECT_EQ(back.p_P_Pa, log.p_P_Pa);
  EXPECT_EQ(back.p_N_Pa, log.p_N_Pa);
  EXPECT_EQ(back.y_m, log.y_m);
  EXPECT_EQ(back.v_m_s, log.v_m_s);
  EXPECT_EQ(back.y_ref_m, log.y_ref_m);
  EXPECT_EQ(back.mass_kg, 17.0);
  EXPECT_EQ(back.sample_time_s, 0.004);
  EXPECT_EQ(back.supply_pressure_Pa, 7.0e5);
  EXPECT_EQ(back.exhaust_pressure_Pa, 1.0e5);
  EXPECT_EQ(back.temperature_K, 293.15);
  EXPECT_EQ(MetadataValue(back.metadata, "experiment"), "tracking");
  EXPECT_EQ(MetadataValue(back.metadata, "seed"), "4");
  EXPECT_EQ(back.t_s[1], 0.004);
  EXPECT_EQ(back.t_s[749], 2.996);
}

TEST(TrackingExperiment, SameSeedGivesTheSameLogAndAnotherSeedAnotherOne) {
  TrackingExperimentOptions options;
  options.duration_s = 2.0;
  options.seed = 11;
  const model::RigLog a = RecordTrackingExperiment(DefaultRigParams(), options);
  const model::RigLog b = RecordTrackingExperiment(DefaultRigParams(), options);
  options.seed = 12;
  const model::RigLog c = RecordTrackingExperiment(DefaultRigParams(), options);
  EXPECT_EQ(model::FormatLog(a), model::FormatLog(b));
  EXPECT_NE(a.p_P_Pa, c.p_P_Pa);
  EXPECT_NE(a.u_V, c.u_V);
}

TEST(TrackingExperiment, CommandIsTheSaturatedLawPlusPrbs) {
  TrackingExperimentOptions options;
  options.duration_s = 2.0;
  const model::RigLog log = RecordTrackingExperiment(DefaultRigParams(), options);
  int plus = 0, minus = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double law = 50.0 * (log.y_ref_m[k] - log.y_m[k]) - 10.0 * log.v_m_s[k];
    const double prbs = log.u_V[k] - law;
    if (std::abs(log.u_V[k]) >= 10.0) continue;  // saturated
    // u is logged to 0.1 mV (half-step 5e-5 V) and y_ref to 0.1 um (50 V/m x 5e-8 m).
    EXPECT_NEAR(std::abs(prbs), 1.5, 5e-5 + 50.0 * 5e-8 + 1e-9) << k;
    (prbs > 0 ? plus : minus) += 1;
    // Held for 3 samples.
    if (k % 3 != 0 && std::abs(log.u_V[k - 1]) < 10.0) {
      const double previous =
          log.u_V[k - 1] - (50.0 * (log.y_ref_m[k - 1] - log.y_m[k - 1]) - 10.0 * log.v_m_s[k - 1]);
      EXPECT_EQ(prbs > 0, previous > 0) << k;
    }
  }
  EXPECT_GT(plus, 200);
  EXPECT_GT(minus, 200);
}

// `record --experiment holds`: d = u - law is one level in [-0.3, 0.3] V for each 10 samples
// (40 ms at 4 ms), the levels spread over that range; reference holds of 1-3 s.
TEST(TrackingExperiment, HoldsExperimentHoldsRandomLevelsWithinTheDither) {
  const TrackingExperimentOptions options = HoldsExperiment(6.0, 0.3, 0.04, 0.004, 5);
  EXPECT_EQ(options.prbs_clock_samples, 10);
  EXPECT_EQ(options.reference.hold_min_s, 1.0);
  EXPECT_EQ(options.reference.hold_max_s, 3.0);
  const model::RigLog log = RecordTrackingExperiment(DefaultRigParams(), options);
  EXPECT_EQ(MetadataValue(log.metadata, "experiment"), "holds");
  EXPECT_EQ(MetadataValue(log.metadata, "dither"), "random_level");
  const double tol = 5e-5 + 50.0 * 5e-8 + 1e-9;  // as above: u to 0.1 mV, y_ref to 0.1 um
  double lo = 1.0, hi = -1.0, previous = 0.0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double d = log.u_V[k] - (50.0 * (log.y_ref_m[k] - log.y_m[k]) - 10.0 * log.v_m_s[k]);
    ASSERT_LT(std::abs(log.u_V[k]), 10.0) << k;  // never saturated here
    EXPECT_LE(std::abs(d), 0.3 + tol) << k;
    if (k % 10 != 0) {
      EXPECT_NEAR(d, previous, 2.0 * tol) << k;
    }
    lo = std::min(lo, d), hi = std::max(hi, d), previous = d;
  }
  EXPECT_LT(lo, -0.2);  // 150 levels uniform in +-0.3 V
  EXPECT_GT(hi, 0.2);
}

// The chirp tail: the reference is the random one up to duration - chirp_s, then
// y_end + A sin(2 pi (f0 tau + (f1 - f0) tau^2 / (2 T))), computed here from the formula.
TEST(TrackingExperiment, ChirpTailFollowsTheLinearChirpAboutWhereTheMovesEnd) {
  TrackingExperimentOptions options = HoldsExperiment(8.0, 0.3, 0.04, 0.004, 6);
  options.chirp_s = 4.0;
  options.chirp_amplitude_m = 0.03;
  const model::RigLog log = RecordTrackingExperiment(DefaultRigParams(), options);
  RandomReferenceOptions moves = options.reference;
  moves.duration_s = 4.0;
  const model::Trajectory reference = RandomReference(moves, options.seed);
  const double centre = reference.At(4.0).y_m;
  int chirp_samples = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double t = log.t_s[k];
    double expected = reference.At(t).y_m;
    if (t >= 4.0) {
      const double tau = t - 4.0;
      expected = centre + 0.03 * std::sin(2.0 * M_PI * (0.2 * tau + 2.8 * tau * tau / 8.0));
      ++chirp_samples;
    }
    EXPECT_NEAR(log.y_ref_m[k], expected, 5.1e-8) << "t = " << t;  // y_ref logged to 0.1 um
  }
  EXPECT_EQ(chirp_samples, 1000);
  EXPECT_EQ(MetadataValue(log.metadata, "chirp_Hz"), "0.2-3");
  options.chirp_s = 8.0;
  EXPECT_THROW(RecordTrackingExperiment(DefaultRigParams(), options), std::exception);
  // A chirp that would swing past an end of the stroke (|y| < stroke / 2) is refused.
  const double half_stroke = 0.5 * DefaultRigParams().geometry.stroke_m;
  options.chirp_s = 4.0;
  options.chirp_amplitude_m = half_stroke - std::abs(centre) + 1e-3;
  EXPECT_THROW(RecordTrackingExperiment(DefaultRigParams(), options), std::invalid_argument);
  options.chirp_amplitude_m = half_stroke - std::abs(centre) - 1e-3;
  EXPECT_NO_THROW(RecordTrackingExperiment(DefaultRigParams(), options));
  // A negative or NaN amplitude is refused as such, not as leaving the stroke.
  for (const double bad : {-0.01, std::nan("")}) {
    options.chirp_amplitude_m = bad;
    try {
      RecordTrackingExperiment(DefaultRigParams(), options);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("chirp amplitude must be finite and >= 0 m"), std::string::npos)
          << e.what();
    }
  }
}

TEST(FlowBench, RecordsTheStaticCharacteristicWithPositiveFlowIntoTheChamber) {
  FlowBenchOptions options;
  options.relative_noise = 0.0;
  const model::FlowMeasurements p = RecordFlowBench(DefaultRigParams(), Chamber::kP, options);
  ASSERT_EQ(p.size(), 21u * 13u);
  // First point: w = -10 V, p = 1.1 bar. Supply leak choked: +1.5e-10 * 1.185 * 7e5 =
  // 1.24425e-4; exhaust 1.015e-8 * 1.185 * 1.1e5 * f(1 / 1.1) with f = 0.4928225: 6.52030e-4.
  EXPECT_EQ(p.u_V.front(), -10.0);
  EXPECT_EQ(p.p_Pa.front(), 1.1e5);
  EXPECT_NEAR(p.qm_kg_per_s.front(), -5.27605e-4, 1e-9);
  // Last input, first pressure: w = +10 V, p = 1.1 bar: choked 1.015e-8 * 1.185 * 7e5 minus the
  // exhaust leak 1.5e-10 * 1.185 * 1.1e5 * 0.4928225 = 8.409789e-3.
  EXPECT_EQ(p.u_V[20 * 13], 10.0);
  EXPECT_NEAR(p.qm_kg_per_s[20 * 13], 8.409789e-3, 1e-9);
  EXPECT_EQ(p.p_Pa.back(), 6.9e5);
  EXPECT_EQ(MetadataValue(p.metadata, "valve"), "P");

  // Valve N: 0.96 C_max, b = 0.32. w = +10 V at 1.1 bar: 1.015 * 0.96e-8 * 1.185 * 7e5 minus
  // 1.44e-10 * 1.185 * 1.1e5 * f_N(1 / 1.1), f_N = 0.4995065: 8.073272e-3.
  const model::FlowMeasurements n = RecordFlowBench(DefaultRigParams(), Chamber::kN, options);
  EXPECT_NEAR(n.qm_kg_per_s[20 * 13], 8.073272e-3, 1e-9);
  EXPECT_EQ(MetadataValue(n.metadata, "valve"), "N");
  EXPECT_EQ(MetadataValue(n.metadata, "input"), "valve's own input w (N valve receives -u)");
}

TEST(FlowBench, NoiseIsHalfAPercentMultiplicative) {
  FlowBenchOptions clean;
  clean.relative_noise = 0.0;
  const FlowBenchOptions noisy;
  const auto a = RecordFlowBench(DefaultRigParams(), Chamber::kP, clean);
  const auto b = RecordFlowBench(DefaultRigParams(), Chamber::kP, noisy);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a.qm_kg_per_s[i]) < 1e-6) continue;
    const double e = b.qm_kg_per_s[i] / a.qm_kg_per_s[i] - 1.0;
    sum += e;
    sum2 += e * e;
    ++n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // 270-odd draws: the sample sd is within ~10 % of 0.005, the mean within ~3 sd / sqrt(n).
  EXPECT_NEAR(sd, 0.005, 0.0006);
  EXPECT_NEAR(mean, 0.0, 0.001);
}

TEST(NominalModel, MatchesThePhysicsSheetAndTheRig) {
  const model::Model m = NominalModelOf(DefaultRigParams());
  EXPECT_EQ(m.mechanics.mass_kg, 27.0);
  EXPECT_EQ(m.mechanics.viscous_N_s_per_m, 50.0);
  EXPECT_EQ(m.mechanics.dry_friction_N, 20.0);
  EXPECT_NEAR(m.mechanics.external_force_N, 31.416, 1e-9);
  EXPECT_EQ(m.geometry.dead_volume_N_m3, 1.0e-5);
  ASSERT_EQ(m.flow.P.phi_kg_per_s.size(), 6u);
  ASSERT_EQ(m.flow.N.psi_neg_kg_per_s_V.size(), 6u);

  // physics.md §3 table for the P valve (b = 0.3, C_max = 1e-8, 1.5 % leak), p = 1..7 bar, and
  // the max fit errors it states for a degree-5 fit (plus the table's rounding).
  const double phi[] = {1.24e-4, 9.04e-5, 6.90e-5, 4.36e-5, 1.14e-5, -3.13e-5, -1.24e-4};
  const double psi_pos[] = {8.30e-4, 8.30e-4, 8.15e-4, 7.65e-4, 6.69e-4, 5.02e-4, 0.0};
  const double psi_neg[] = {0.0, 2.27e-4, 3.55e-4, 4.74e-4, 5.93e-4, 7.11e-4, 8.30e-4};
  const auto eval = [](const std::vector<double>& c, double bar) {
    return model::EvaluatePolynomial(std::span<const double>(c), bar * 1e5);
  };
  for (int i = 0; i < 7; ++i) {
    const double bar = 1.0 + i;
    EXPECT_NEAR(eval(m.flow.P.phi_kg_per_s, bar), phi[i], 1.3e-5 + 1e-6) << bar;
    EXPECT_NEAR(eval(m.flow.P.psi_pos_kg_per_s_V, bar), psi_pos[i], 8.9e-5 + 1e-6) << bar;
    EXPECT_NEAR(eval(m.flow.P.psi_neg_kg_per_s_V, bar), psi_neg[i], 3.3e-5 + 1e-6) << bar;
  }
  // The N valve has 4 % less conductance: its gains are ~4 % lower where the flow is choked
  // (psi_pos at 1-2 bar: 0.96 * 8.295e-4 = 7.963e-4).
  EXPECT_NEAR(eval(m.flow.N.psi_pos_kg_per_s_V, 1.5), 7.963e-4, 8.9e-5);
  EXPECT_LT(eval(m.flow.N.psi_pos_kg_per_s_V, 1.5), eval(m.flow.P.psi_pos_kg_per_s_V, 1.5));
  EXPECT_TRUE(m.fit.contains("P"));
}

}  // namespace
}  // namespace pneumo::rig

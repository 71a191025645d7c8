// Tune on the sample data as the pipeline runs it (Release only: each tuning is ~10^4 closed
// loops). The expected outcomes are the spec's own limits and, for the rig, the targets:
// nothing here is read off the program's output.
#include <gtest/gtest.h>

#include <cmath>

#include "pneumo/model/json_io.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/tune/envelope.hpp"
#include "pneumo/tune/proof.hpp"
#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::tune {
namespace {

struct Tuned {
  validate::Scenario scenario;  // the base: identified model (re-centred mass), whole box
  TuneResult result;
};

Tuned TuneSampleData(bool gentle, bool envelope) {
  Tuned t;
  model::Model m = model::ReadModel(PNEUMO_SOURCE_DIR "/data/identified_model.json");
  model::UncertaintyBox box = model::ReadBox(PNEUMO_SOURCE_DIR "/data/identified_box.json");
  if (envelope) WidenMass({15.0, 50.0}, &m, &box);
  t.scenario.gains.model = m;
  t.scenario.box = box;
  t.scenario.trajectory = gentle ? model::ReadTrajectory(PNEUMO_SOURCE_DIR "/data/trajectory_gentle.json")
                                 : model::PaperTrajectory(m.geometry.stroke_m);
  TuneOptions o;
  o.spec = validate::DefaultSpec();
  o.threads = 2;
  t.result = Tune(t.scenario, o);
  t.scenario.gains.controller = t.result.gains;
  return t;
}

validate::ValidationResult ValidateWholeBox(const Tuned& t) {
  validate::ValidationOptions vo;
  vo.sampling.random_runs = 1000;
  vo.threads = 2;
  return validate::Validate(t.scenario, validate::DefaultSpec(), vo);
}

// The tuned gains on the virtual rig (its own physics: ISO valves with a 2 ms spool lag,
// Stribeck friction, the model never saw them) at 17, 27 and 47 kg meet these limits.
struct RigLimits {
  double max_error_m, steady_state_m, vibration_m_s;
};
void ExpectOnTheRig(const Tuned& t, const RigLimits& limits) {
  for (double mass : {17.0, 27.0, 47.0}) {
    rig::RigParams params = rig::DefaultRigParams();
    params.mass_kg = mass;
    params.sample_time_s = t.result.gains.sample_time_s;
    rig::VirtualRig plant(params, {});
    model::TwistingLaw law(t.scenario.gains);
    validate::ClosedLoopSimulator sim(t.scenario.trajectory);
    const validate::RunResult r = sim.Run(&plant, &law);
    EXPECT_LE(r.metrics.max_error_m, limits.max_error_m) << mass << " kg";
    EXPECT_LE(r.metrics.steady_state_error_m, limits.steady_state_m) << mass << " kg";
    EXPECT_LE(r.metrics.vibration_rms_m_s, limits.vibration_m_s) << mass << " kg";
    EXPECT_FALSE(r.stopped_at_end_stop) << mass << " kg";
  }
}
// The spec's own limits (data/spec_default.json), and the rig targets (the paper's
// hardware reached 2.12 mm and 86 um at 27 kg).
constexpr RigLimits kSpecLimits{3e-3, 100e-6, 4.5e-3};
constexpr RigLimits kRigTargets{1.0e-3, 50e-6, 4.5e-3};

TEST(TuneWholeBox, PaperTrajectoryWithThePayloadEnvelope) {
  const Tuned t = TuneSampleData(false, true);
  const MassRange masses = BoxMassRange(t.scenario.gains.model, t.scenario.box);
  EXPECT_NEAR(masses.lo_kg, 15.0, 1e-9);
  EXPECT_NEAR(masses.hi_kg, 50.0, 1e-9);
  EXPECT_LE(t.result.final.objective, 1.0);
  const validate::ValidationResult v = ValidateWholeBox(t);
  EXPECT_TRUE(v.verdict.pass) << v.verdict.failures << " of " << v.verdict.runs << " runs fail";
  // On the paper's 0.6 m/s moves the rig's spool lag costs accuracy the model does not see: the
  // tuned gains meet the spec there, and miss the 1.0 mm target at 17 kg (README, trade-off).
  ExpectOnTheRig(t, kSpecLimits);

  // A coarse grid of hand gains (4 x 4 x 4 = 64) on the same scenarios: none beats the tuning.
  for (double alpha_m : {5.0, 15.0, 40.0, 100.0})
    for (double ratio : {1.5, 3.0, 5.0, 8.0})
      for (double lambda : {5.0, 12.0, 25.0, 50.0}) {
        model::ControllerSettings g = t.result.gains;
        g.alpha_m = alpha_m, g.alpha_M = alpha_m * ratio, g.lambda_per_s = lambda;
        const Evaluation e = Evaluate(t.scenario, g, t.result.scenarios, validate::DefaultSpec(), 2);
        EXPECT_GE(e.objective, t.result.final.objective)
            << "alpha_m " << alpha_m << ", alpha_M " << alpha_m * ratio << ", lambda " << lambda;
      }
}

TEST(TuneWholeBox, GentleTrajectoryWithThePayloadEnvelope) {
  const Tuned t = TuneSampleData(true, true);
  const validate::ValidationResult v = ValidateWholeBox(t);
  EXPECT_TRUE(v.verdict.pass) << v.verdict.failures << " of " << v.verdict.runs << " runs fail";
  ExpectOnTheRig(t, kRigTargets);
}

TEST(TuneWholeBox, BothTrajectoriesOverTheIdentifiedBoxAlone) {
  for (bool gentle : {false, true}) {
    const Tuned t = TuneSampleData(gentle, false);
    const validate::ValidationResult v = ValidateWholeBox(t);
    EXPECT_TRUE(v.verdict.pass) << (gentle ? "gentle: " : "paper: ") << v.verdict.failures << " of "
                                << v.verdict.runs << " runs fail";
  }
}

// The certificate and the validation disagree, and each says so on its own.
TEST(TuneWholeBox, ShownWithoutAProof) {
  const Tuned t = TuneSampleData(false, true);
  const validate::ValidationResult v = ValidateWholeBox(t);
  ASSERT_TRUE(v.verdict.pass);
  synthesize::BoundsOptions bo;
  // On the paper's trajectory the law needs > 10 V just to cancel A0 on the nominal model, even
  // on the tube (synthesize's finding, README): eq. 18 can hold nowhere, whatever the gains.
  const model::Model& m = t.scenario.gains.model;
  const synthesize::Domain tube =
      ProofDomain(synthesize::DomainKind::kTube, m, t.scenario.box, t.scenario.trajectory, t.result.gains);
  const Proof proof = LargestProvenFraction(m, t.scenario.box, tube, t.result.gains, bo);
  EXPECT_FALSE(proof.holds);
  EXPECT_EQ(proof.box_fraction, 0.0);
  EXPECT_GT(proof.certificate.u_peak_V, t.result.gains.u_max_V);
}

}  // namespace
}  // namespace pneumo::tune

// Tune's objective and search on a short trajectory (cheap enough for the sanitizer builds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "support/paper_model.hpp"

namespace pneumo::tune {
namespace {

validate::Scenario ShortScenario() {
  validate::Scenario s;
  s.gains.model = test::PaperModel();
  s.gains.controller = {"twisting", 20.0, 80.0, 30.0, 0.004, 10.0};
  // 5 cm in 0.5 s between short holds: 1.2 s, 300 samples.
  s.trajectory = model::Trajectory(0.0, {{model::Segment::Kind::kHold, 0.2, 0.0},
                                         {model::Segment::Kind::kMove, 0.5, 0.05},
                                         {model::Segment::Kind::kHold, 0.5, 0.0}});
  s.box = validate::ScaledBox(model::UncertaintyBox{}, 0.2);
  return s;
}

validate::Spec TrackingSpec() {
  validate::Spec spec;
  spec.rules = {{"max_tracking_error", "max_error_m", std::nullopt, 0.003, ""},
                {"chattering", "vibration_rms_m_s", std::nullopt, 0.0045, ""}};
  return spec;
}

// A search and falsifier small enough for the sanitizer builds.
TuneOptions CheapOptions() {
  TuneOptions o;
  o.spec = TrackingSpec();
  o.lhs_scenarios = 2;
  o.threads = 2;
  o.global_evaluations = 7;
  o.local_evaluations = 3;
  o.falsify_budget = 8;
  o.falsify_batch = 4;
  return o;
}

bool SamePlant(const model::Perturbation& x, const model::Perturbation& y) {
  return x.mass == y.mass && x.viscous == y.viscous && x.dry_friction == y.dry_friction &&
         x.phi_P == y.phi_P && x.phi_N == y.phi_N && x.psi_P == y.psi_P && x.psi_N == y.psi_N;
}

TEST(TuneEvaluate, IsTheWorstExcessOverTheSetForAnyThreadCount) {
  const validate::Scenario base = ShortScenario();
  const auto set = InitialScenarios(base.box, 3, 7);
  ASSERT_EQ(set.size(), 1 + validate::kCornerCount + 3);
  EXPECT_EQ(set.front().kind, validate::SampleKind::kNominal);
  const validate::Spec spec = TrackingSpec();
  const model::ControllerSettings g{"twisting", 15.0, 60.0, 20.0, 0.004, 10.0};
  const Evaluation one = Evaluate(base, g, set, spec, 1);
  const Evaluation two = Evaluate(base, g, set, spec, 2);
  EXPECT_EQ(one.objective, two.objective);  // common random numbers: a function of the gains
  EXPECT_EQ(one.worst_scenario, two.worst_scenario);

  // The same maximum, run by run, with the law and simulator of validate's RunPoint.
  validate::Scenario s = base;
  s.gains.controller = g;
  model::TwistingLaw law(s.gains);
  validate::ClosedLoopSimulator sim(s.trajectory, s.metrics);
  double worst = -1.0;
  for (const validate::Sample& sample : set) {
    const validate::RunResult r = validate::RunPoint(s, sample.perturbation, sample.sensor_seed, &sim, &law);
    worst = std::max({worst, r.metrics.max_error_m / 0.003, r.metrics.vibration_rms_m_s / 0.0045});
  }
  EXPECT_DOUBLE_EQ(one.objective, worst);
}

TEST(Tune, StaysInItsBoundsAndBudgetAndReportsTheObjectiveOfItsGains) {
  const validate::Scenario base = ShortScenario();
  TuneOptions o = CheapOptions();
  o.max_rounds = 2;
  o.noise_draws_per_plant = 2;
  const std::size_t set = (1 + validate::kCornerCount + 2) * 2;
  o.budget = 14 * set;
  o.start = model::ControllerSettings{"twisting", 20.0, 80.0, 30.0, 0.004, 10.0};
  const TuneResult r = Tune(base, o);
  EXPECT_GE(r.gains.alpha_m, o.bounds.alpha_m_min);
  EXPECT_LE(r.gains.alpha_m, o.bounds.alpha_m_max * (1 + 1e-12));
  EXPECT_GT(r.gains.alpha_M, r.gains.alpha_m * o.bounds.ratio_min * (1 - 1e-12));
  EXPECT_GE(r.gains.lambda_per_s, o.bounds.lambda_min_per_s * (1 - 1e-12));
  EXPECT_EQ(r.gains.sample_time_s, 0.004);
  EXPECT_LE(r.simulations, o.budget + r.scenarios.size());  // + the final evaluation
  EXPECT_FALSE(r.stop_reason.empty());
  ASSERT_FALSE(r.rounds.empty());
  // What it reports is what its gains do on its final set; the start's J is its exact J.
  const Evaluation check = Evaluate(base, r.gains, r.scenarios, o.spec, 1);
  EXPECT_EQ(check.objective, r.final.objective);
  ASSERT_TRUE(r.start_objective.has_value());
  const auto initial = WithNoiseDraws(InitialScenarios(base.box, 2, validate::SampleSeed(o.seed, 0x74756e65)),
                                      2, validate::SampleSeed(o.seed, 0x64726177));
  ASSERT_EQ(initial.size(), set);
  EXPECT_EQ(*r.start_objective, Evaluate(base, *o.start, initial, o.spec, 1).objective);
}

// With noise_joins the breaking noise draws join the set as found plants do: each round joins at
// most that many, only of those that broke the spec, and the final set is the initial one plus
// every round's joins (plants and draws); what Tune reports is its gains' J on that set.
TEST(Tune, NoiseDrawsThatBreakTheSpecJoinTheSet) {
  const validate::Scenario base = ShortScenario();
  TuneOptions o = CheapOptions();
  o.spec.rules[0].max = 0.0003;  // 0.3 mm: some draws break it every round, more than joins allow
  o.max_rounds = 3;
  o.noise_joins = 2;
  const std::size_t initial = 1 + validate::kCornerCount + 2;
  o.budget = 40 * initial;
  const TuneResult r = Tune(base, o);
  ASSERT_FALSE(r.rounds.empty());
  std::size_t joined = 0, breaking = 0;
  for (const Round& k : r.rounds) {
    std::printf("round: J %.4g over %zu, replicates %zu, breaking %zu, joined %zu\n", k.objective,
                k.scenarios, k.replicates, k.replicates_breaking, k.replicates_added);
    EXPECT_LE(k.replicates_added, o.noise_joins);
    EXPECT_LE(k.replicates_added, k.replicates_breaking);
    EXPECT_EQ(k.replicates, k.scenarios * o.noise_draws);
    EXPECT_TRUE(k.replicates_added == 0 || k.added);
    joined += k.replicates_added;
    breaking += k.replicates_breaking;
  }
  EXPECT_GT(breaking, 0u) << "the limit was meant to be broken by some draws";
  EXPECT_GT(joined, 0u);
  // Each round's set is the previous one plus what joined it: the last round's, plus its own joins.
  for (std::size_t k = 1; k < r.rounds.size(); ++k)
    EXPECT_GE(r.rounds[k].scenarios, r.rounds[k - 1].scenarios + r.rounds[k - 1].replicates_added);
  EXPECT_GE(r.scenarios.size(), initial + joined);
  EXPECT_EQ(Evaluate(base, r.gains, r.scenarios, o.spec, 1).objective, r.final.objective);
}

// The cutting plane: a set that knows only the nominal plant meets a spec that the box's heavy
// corners break; the falsifier must find such a plant, and what it adds must break the spec when
// run again on its own.
TEST(TuneFalsify, FindsWhatTheSetDoesNotKnowAndOnlyThat) {
  validate::Scenario base = ShortScenario();
  base.box = model::UncertaintyBox{};  // Table I: mass +-50 %
  const model::ControllerSettings g{"twisting", 15.0, 60.0, 20.0, 0.004, 10.0};
  validate::Scenario s = base;
  s.gains.controller = g;
  model::TwistingLaw law(s.gains);
  validate::ClosedLoopSimulator sim(s.trajectory, s.metrics);
  const auto all = InitialScenarios(base.box, 0, 3);
  const double nominal = validate::RunPoint(s, all[0].perturbation, all[0].sensor_seed, &sim, &law).metrics.max_error_m;
  double worst_corner = 0.0;
  for (std::size_t i = 1; i < all.size(); ++i)
    worst_corner = std::max(worst_corner,
                            validate::RunPoint(s, all[i].perturbation, all[i].sensor_seed, &sim, &law).metrics.max_error_m);
  ASSERT_GT(worst_corner, 1.2 * nominal);  // the box matters for this trajectory
  TuneOptions o;
  o.spec.rules = {{"max_tracking_error", "max_error_m", std::nullopt, 0.5 * (nominal + worst_corner), ""}};
  o.threads = 2;
  o.falsify_batch = 32;
  o.falsify_budget = 40;
  const std::vector<validate::Sample> nominal_only = {all[0]};
  const double set_objective = nominal / *o.spec.rules[0].max;
  ASSERT_LT(set_objective, 1.0);
  const Falsified f = Falsify(base, g, nominal_only, set_objective, o, 0, 1000);
  ASSERT_FALSE(f.added.empty());
  EXPECT_GT(f.score, 1.0);
  for (const validate::Sample& a : f.added) {
    const double e = validate::RunPoint(s, a.perturbation, a.sensor_seed, &sim, &law).metrics.max_error_m;
    EXPECT_GT(e, *o.spec.rules[0].max);
  }
  EXPECT_LE(f.simulations, 1000u);
  // With a limit above anything the box does, nothing joins.
  o.spec.rules[0].max = 10.0 * worst_corner;
  EXPECT_TRUE(Falsify(base, g, nominal_only, nominal / *o.spec.rules[0].max, o, 0, 1000).added.empty());
}

// Noise replicates: every run of the set again under fresh sensor seeds, measured and counted;
// the worst noise_joins of those that break the spec join the set, as plant and draw.
TEST(TuneFalsify, NoiseReplicatesAreTheSetsPlantsUnderFreshNoise) {
  const validate::Scenario base = ShortScenario();
  const model::ControllerSettings g{"twisting", 15.0, 60.0, 20.0, 0.004, 10.0};
  validate::Scenario s = base;
  s.gains.controller = g;
  model::TwistingLaw law(s.gains);
  validate::ClosedLoopSimulator sim(s.trajectory, s.metrics);
  const auto error = [&](const validate::Sample& a) {
    return validate::RunPoint(s, a.perturbation, a.sensor_seed, &sim, &law).metrics.max_error_m;
  };
  const auto all = InitialScenarios(base.box, 0, 3);
  const std::vector<validate::Sample> set(all.begin(), all.begin() + 9);  // nominal, 8 corners
  double set_worst = 0.0;
  for (const auto& a : set) set_worst = std::max(set_worst, error(a));

  TuneOptions o;
  o.threads = 2;
  o.falsify_batch = 0;
  o.falsify_budget = 1;
  o.noise_draws = 6;
  o.spec.rules = {{"max_tracking_error", "max_error_m", std::nullopt, 100.0 * set_worst, ""}};
  const Falsified measured = Falsify(base, g, set, 0.01, o, 0, 1000);
  EXPECT_EQ(measured.replicates, 9u * 6u);  // every run of the set, six fresh draws each
  EXPECT_EQ(measured.replicates_breaking, 0u);
  EXPECT_TRUE(measured.added.empty());
  const double replicate_worst = measured.replicate_score * 100.0 * set_worst;
  ASSERT_GT(replicate_worst, set_worst);  // some fresh draw is worse than the set's own

  EXPECT_EQ(measured.replicates_added, 0u);

  // A limit just under the replicates' worst: the set meets it, a draw breaks it. With
  // noise_joins 0 it is counted and nothing joins.
  const double limit = set_worst + 0.9 * (replicate_worst - set_worst);
  o.spec.rules[0].max = limit;
  o.noise_joins = 0;
  const Falsified kept = Falsify(base, g, set, set_worst / limit, o, 0, 1000);
  EXPECT_GE(kept.replicates_breaking, 1u);
  EXPECT_LE(kept.replicates_breaking, kept.replicates);
  EXPECT_TRUE(kept.added.empty());

  // With noise_joins, the breaking draws join, at most that many, worst first: each rerun here
  // under its own seed breaks the limit, and is one of the set's plants under a seed the set
  // does not hold.
  o.spec.rules[0].max = set_worst + 0.3 * (replicate_worst - set_worst);
  o.noise_joins = 0;
  const std::size_t breaking = Falsify(base, g, set, set_worst / *o.spec.rules[0].max, o, 0, 1000).replicates_breaking;
  ASSERT_GE(breaking, 2u);
  o.noise_joins = breaking - 1;
  const Falsified joined = Falsify(base, g, set, set_worst / *o.spec.rules[0].max, o, 0, 1000);
  EXPECT_EQ(joined.replicates_breaking, breaking);
  EXPECT_EQ(joined.replicates_added, breaking - 1);
  ASSERT_EQ(joined.added.size(), breaking - 1);  // no batch, and the search finds nothing new here
  double previous = INFINITY;
  for (const validate::Sample& a : joined.added) {
    const double e = error(a);
    EXPECT_GT(e, *o.spec.rules[0].max);
    EXPECT_LE(e, previous);
    previous = e;
    bool plant_of_the_set = false, seed_of_the_set = false;
    for (const auto& p : set) {
      plant_of_the_set |= SamePlant(p.perturbation, a.perturbation);
      seed_of_the_set |= p.sensor_seed == a.sensor_seed;
    }
    EXPECT_TRUE(plant_of_the_set);
    EXPECT_FALSE(seed_of_the_set);
  }
  // The one left out is the least bad of the breaking draws: with room for all, it is the one
  // more that joins, and no worse than the last joined one.
  o.noise_joins = breaking;
  const Falsified every = Falsify(base, g, set, set_worst / *o.spec.rules[0].max, o, 0, 1000);
  ASSERT_EQ(every.added.size(), breaking);
  std::size_t left_out = 0;
  for (const validate::Sample& a : every.added) {
    bool joined_before = false;
    for (const validate::Sample& b : joined.added)
      joined_before |= a.sensor_seed == b.sensor_seed && SamePlant(a.perturbation, b.perturbation);
    if (joined_before) continue;
    ++left_out;
    EXPECT_GT(error(a), *o.spec.rules[0].max);
    EXPECT_LE(error(a), previous);
  }
  EXPECT_EQ(left_out, 1u);
}

// Each plant under its own seed, then under fresh ones, draw-major.
TEST(TuneNoiseDraws, EveryPlantUnderItsOwnSeedThenFreshOnes) {
  const auto plants = InitialScenarios(validate::ScaledBox(model::UncertaintyBox{}, 0.2), 2, 5);
  const auto set = WithNoiseDraws(plants, 3, 11);
  ASSERT_EQ(set.size(), 3 * plants.size());
  std::vector<std::uint64_t> seeds;
  for (std::size_t d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < plants.size(); ++i) {
      const validate::Sample& s = set[d * plants.size() + i];
      EXPECT_EQ(s.perturbation.mass, plants[i].perturbation.mass);
      EXPECT_EQ(s.perturbation.psi_N, plants[i].perturbation.psi_N);
      if (d == 0) {
        EXPECT_EQ(s.sensor_seed, plants[i].sensor_seed);
      }
      seeds.push_back(s.sensor_seed);
    }
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end()) << "every draw its own seed";
  EXPECT_EQ(WithNoiseDraws(plants, 1, 11).size(), plants.size());
}

TEST(Tune, RefusesUnusableOptions) {
  const validate::Scenario base = ShortScenario();
  TuneOptions o;
  EXPECT_THROW(Tune(base, o), std::invalid_argument);  // no rules
  o.spec = TrackingSpec();
  o.bounds.ratio_min = 1.0;                             // alpha_M > alpha_m is required
  EXPECT_THROW(Tune(base, o), std::invalid_argument);
  o.bounds = {};
  o.budget = 10;                                        // not one evaluation of 3 x 153 scenarios
  EXPECT_THROW(Tune(base, o), std::invalid_argument);
  o.budget = TuneOptions{}.budget;
  o.noise_draws = 0;                                    // joins come from the noise replicates
  o.noise_joins = 1;
  EXPECT_THROW(Tune(base, o), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::tune

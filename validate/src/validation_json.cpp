#include "pneumo/validate/validation_json.hpp"

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/binding.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/metric_table.hpp"

#ifndef PNEUMO_VERSION
#define PNEUMO_VERSION "unknown"
#endif

namespace pneumo::validate {

using nlohmann::json;

json FactorsJson(const model::Perturbation& p) {
  json j = json::object();
  const Factors f = ToFactors(p);
  for (std::size_t d = 0; d < kFactorCount; ++d) j[FactorNames()[d]] = f[d];
  // Only under a box with phi_abs_kg_per_s > 0: files of boxes without it stay as they were.
  if (p.phi_P_offset_kg_per_s != 0.0 || p.phi_N_offset_kg_per_s != 0.0) {
    j["phi_P_offset_kg_per_s"] = p.phi_P_offset_kg_per_s;
    j["phi_N_offset_kg_per_s"] = p.phi_N_offset_kg_per_s;
  }
  return j;
}

json MetricsJson(const RunResult& run) {
  json j = json::object();
  for (const MetricInfo& m : MetricTable()) j[std::string(m.name)] = m.value(run);
  return j;
}

json RunToJson(const Scenario& scenario, const Spec& spec, const RunRecord& run) {
  return {{"index", run.sample.index},
          {"kind", ToString(run.sample.kind)},
          {"sensor_seed", run.sample.sensor_seed},
          {"factors", FactorsJson(run.sample.perturbation)},
          {"mass_kg", TrueMass_kg(scenario, run.sample.perturbation)},
          {"metrics", MetricsJson(run.result)},
          {"broken_rules", BrokenRules(spec, run.result)}};
}

json ValidationBlock(const ValidationResult& r, const Spec& spec, const std::string& box_source) {
  const SamplingOptions& sampling = r.plan.options();
  json aggregates = json::object();
  for (const MetricSummary& s : r.aggregates.metrics)
    aggregates[s.name] = {{"p50", s.p50}, {"p95", s.p95}, {"p99", s.p99}, {"max", s.max},
                          {"max_index", s.max_index}};
  json worst = json::array();
  for (std::size_t i : r.aggregates.worst_by_error)
    worst.push_back(RunToJson(r.scenario, spec, r.monte_carlo.runs[i]));
  json rules = json::array();
  for (const RuleOutcome& o : r.verdict.rules) {
    json jr = {{"name", o.rule.name}, {"metric", o.rule.metric}, {"failures", o.failures},
               {"worst_value", o.worst_value}, {"worst_index", o.worst_index}};
    if (o.rule.max) jr["max"] = *o.rule.max;
    if (o.rule.min) jr["min"] = *o.rule.min;
    rules.push_back(jr);
  }
  json worst_case = nullptr;
  if (r.worst_case) {
    const FalsifyResult& w = *r.worst_case;
    worst_case = {{"method", w.method},
                  {"simulations", w.simulations},
                  {"started_from", w.start_indices},
                  {"start_max_error_m", w.start_max_error_m},
                  {"sensor_seed", w.sensor_seed},
                  {"factors", FactorsJson(w.worst)},
                  {"mass_kg", TrueMass_kg(r.scenario, w.worst)},
                  {"metrics", MetricsJson(w.result)},
                  {"broken_rules", w.broken_rules}};
  }
  // `passed` at the top is what the runtime's gains gate reads before it drives a bench.
  return {{"passed", r.verdict.pass},
          {"tool", std::string("pneumo validate ") + PNEUMO_VERSION},
          {"plant", ToString(r.scenario.plant)},
          {"trajectory", model::ToJson(r.scenario.trajectory)},
          {"sample_time_s", r.scenario.gains.controller.sample_time_s},
          {"box", model::ToJson(r.scenario.box)},
          {"box_source", box_source},
          {"sampling",
           {{"method", ToString(sampling.method)},
            {"random_runs", sampling.random_runs},
            {"corners", sampling.include_corners ? kCornerCount : 0},
            {"nominal", 1}}},
          {"runs", r.monte_carlo.runs.size()},
          {"seed", sampling.seed},
          {"threads", r.monte_carlo.threads},
          {"spec", ToJson(spec)},
          {"aggregates", aggregates},
          {"worst_runs", worst},
          {"verdict",
           {{"pass", r.verdict.pass},
            {"failures", r.verdict.failures},
            {"failure_probability_upper", r.verdict.failure_probability_upper},
            {"confidence", spec.confidence},
            {"failing_indices", r.verdict.failing_indices},
            {"counterexample", r.verdict.counterexample},
            {"reasons", r.verdict.reasons},
            {"rules", rules}}},
          {"worst_case", worst_case},
          // The gains this ran (model/binding.hpp): the gate refuses the block once they change.
          {"binds", model::BindingJson(r.scenario.gains)}};
}

void WriteValidationIntoGains(const std::string& path, const json& block) {
  (void)model::ReadGains(path);  // a gains file, or a FormatError naming it
  // Keep every other block, in its order, exactly as read.
  nlohmann::ordered_json file = nlohmann::ordered_json::parse(model::ReadWholeFile(path));
  file["validation"] = nlohmann::ordered_json::parse(block.dump());
  model::WriteFileAtomically(path, file.dump(2) + "\n");
}

}  // namespace pneumo::validate

#include "pneumo/validate/spec.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/clopper_pearson.hpp"
#include "pneumo/validate/metric_table.hpp"

namespace pneumo::validate {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& name, const std::string& pointer, const std::string& what) {
  throw model::FormatError(name + ": " + (pointer.empty() ? "/" : pointer) + ": " + what);
}

void OnlyKeys(const json& j, const std::string& name, const std::string& pointer,
              const std::set<std::string>& allowed) {
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key)) Fail(name, pointer + "/" + key, "unknown key");
}

double Number(const json& j, const std::string& key, const std::string& name,
              const std::string& pointer) {
  const json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    Fail(name, pointer + "/" + key, "expected a finite number");
  return v.get<double>();
}

std::string String(const json& j, const std::string& key, const std::string& name,
                   const std::string& pointer) {
  if (!j.contains(key)) Fail(name, pointer + "/" + key, "missing");
  if (!j.at(key).is_string()) Fail(name, pointer + "/" + key, "expected a string");
  return j.at(key).get<std::string>();
}

}  // namespace

Spec SpecFromJson(const json& j, const std::string& name) {
  if (!j.is_object()) Fail(name, "", "expected a JSON object");
  if (String(j, "schema", name, "") != kSpecSchema)
    Fail(name, "/schema", std::string("expected \"") + kSpecSchema + "\"");
  OnlyKeys(j, name, "", {"schema", "description", "sliding_band_m_s", "rules", "verdict"});
  Spec s;
  if (j.contains("description")) s.description = String(j, "description", name, "");
  if (j.contains("sliding_band_m_s")) {
    s.sliding_band_m_s = Number(j, "sliding_band_m_s", name, "");
    if (!(s.sliding_band_m_s > 0.0)) Fail(name, "/sliding_band_m_s", "expected a positive number");
  }
  if (!j.contains("rules") || !j.at("rules").is_array() || j.at("rules").empty())
    Fail(name, "/rules", "expected a non-empty array of rules");
  std::set<std::string> names;
  for (std::size_t i = 0; i < j.at("rules").size(); ++i) {
    const json& r = j.at("rules")[i];
    const std::string p = "/rules/" + std::to_string(i);
    if (!r.is_object()) Fail(name, p, "expected an object");
    OnlyKeys(r, name, p, {"name", "metric", "min", "max", "why"});
    Rule rule;
    rule.name = String(r, "name", name, p);
    if (!names.insert(rule.name).second) Fail(name, p + "/name", "duplicate rule name \"" + rule.name + "\"");
    rule.metric = String(r, "metric", name, p);
    if (!FindMetric(rule.metric)) {
      std::string known;
      for (const MetricInfo& m : MetricTable()) known += (known.empty() ? "" : ", ") + std::string(m.name);
      Fail(name, p + "/metric", "unknown metric \"" + rule.metric + "\" (known: " + known + ")");
    }
    if (r.contains("min")) rule.min = Number(r, "min", name, p);
    if (r.contains("max")) rule.max = Number(r, "max", name, p);
    if (!rule.min && !rule.max) Fail(name, p, "a rule needs \"max\", \"min\" or both");
    if (r.contains("why")) rule.why = String(r, "why", name, p);
    s.rules.push_back(rule);
  }
  if (j.contains("verdict")) {
    const json& v = j.at("verdict");
    if (!v.is_object()) Fail(name, "/verdict", "expected an object");
    OnlyKeys(v, name, "/verdict",
             {"max_failed_runs", "max_failure_probability", "confidence", "fail_on_counterexample"});
    if (v.contains("max_failed_runs")) {
      const double n = Number(v, "max_failed_runs", name, "/verdict");
      if (n < 0 || n != std::floor(n)) Fail(name, "/verdict/max_failed_runs", "expected a count >= 0");
      // 1e300 is an integer too, but no count of runs (and no size_t: the cast is undefined).
      if (n > 9007199254740992.0)
        Fail(name, "/verdict/max_failed_runs", "expected a count of runs, at most 2^53");
      s.max_failed_runs = static_cast<std::size_t>(n);
    }
    if (v.contains("max_failure_probability")) {
      s.max_failure_probability = Number(v, "max_failure_probability", name, "/verdict");
      if (s.max_failure_probability < 0.0 || s.max_failure_probability > 1.0)
        Fail(name, "/verdict/max_failure_probability", "expected a probability in [0, 1]");
    }
    if (v.contains("confidence")) {
      s.confidence = Number(v, "confidence", name, "/verdict");
      if (!(s.confidence > 0.0 && s.confidence < 1.0))
        Fail(name, "/verdict/confidence", "expected a number in (0, 1)");
    }
    if (v.contains("fail_on_counterexample")) {
      if (!v.at("fail_on_counterexample").is_boolean())
        Fail(name, "/verdict/fail_on_counterexample", "expected true or false");
      s.fail_on_counterexample = v.at("fail_on_counterexample").get<bool>();
    }
  }
  return s;
}

json ToJson(const Spec& s) {
  json rules = json::array();
  for (const Rule& r : s.rules) {
    json jr = {{"name", r.name}, {"metric", r.metric}};
    if (r.min) jr["min"] = *r.min;
    if (r.max) jr["max"] = *r.max;
    if (!r.why.empty()) jr["why"] = r.why;
    rules.push_back(jr);
  }
  json j = {{"schema", kSpecSchema},
            {"sliding_band_m_s", s.sliding_band_m_s},
            {"rules", rules},
            {"verdict",
             {{"max_failed_runs", s.max_failed_runs},
              {"max_failure_probability", s.max_failure_probability},
              {"confidence", s.confidence},
              {"fail_on_counterexample", s.fail_on_counterexample}}}};
  if (!s.description.empty()) j["description"] = s.description;
  return j;
}

Spec ReadSpec(const std::string& path) { return SpecFromJson(model::ReadJsonFile(path), path); }

Spec DefaultSpec() {
  Spec s;
  s.description =
      "Default pass rule for the 32/20 mm, 0.5 m bench on the paper's trajectory (built in; "
      "the same as data/spec_default.json).";
  s.rules = {
      {"max_tracking_error", "max_error_m", std::nullopt, 0.003,
       "max |y - y_ref| over the run <= 3 mm, 1.2 % of the 250 mm move (paper: 2.12 mm and 1.81 mm)"},
      {"steady_state_error", "steady_state_error_m", std::nullopt, 1.0e-4,
       "mean |y - y_ref| at the end of every hold <= 0.1 mm (paper: 86 um and 92 um)"},
      {"chattering", "vibration_rms_m_s", std::nullopt, 0.0045,
       "vibration of the carriage: RMS of v - v_ref above 10 Hz <= 4.5 mm/s, the ISO 10816-1 "
       "class I limit above which vibration damages a machine (zone D). Chattering is judged on "
       "the motion, as the paper defines it: u switches by design (eq. 15 with the twisting v), "
       "by (alpha_m + alpha_M) / B0, so RMS du is reported, not limited. Set 1.8 mm/s (zone B) "
       "for unrestricted long-term operation"},
      {"saturation", "saturated_fraction", std::nullopt, 0.05,
       "the law asks for more than u_max on at most 5 % of the samples"},
      {"end_stops", "end_stop_touched", std::nullopt, 0.0, "the carriage never touches an end stop"},
  };
  return s;
}

double RuleValue(const Rule& rule, const RunResult& run) {
  const auto info = FindMetric(rule.metric);
  PNEUMO_CHECK(info.has_value());
  return info->value(run);
}

bool Meets(const Rule& rule, double value) {
  if (!std::isfinite(value)) return false;
  if (rule.max && value > *rule.max) return false;
  if (rule.min && value < *rule.min) return false;
  return true;
}

bool Passes(const Spec& spec, const RunResult& run) {
  for (const Rule& r : spec.rules)
    if (!Meets(r, RuleValue(r, run))) return false;
  return true;
}

std::vector<std::string> BrokenRules(const Spec& spec, const RunResult& run) {
  std::vector<std::string> broken;
  for (const Rule& r : spec.rules)
    if (!Meets(r, RuleValue(r, run))) broken.push_back(r.name);
  return broken;
}

double RuleExcess(const Rule& rule, double value) {
  if (!std::isfinite(value)) return INFINITY;
  // A limit that is not positive gives no scale: only met (0) or broken (2).
  const double unscaled = Meets(rule, value) ? 0.0 : 2.0;
  double e = 0.0;
  if (rule.max) e = std::max(e, *rule.max > 0.0 ? value / *rule.max : unscaled);
  if (rule.min) {
    // min / value grows without bound as value falls to 0; at or below 0 it is infinite.
    if (*rule.min > 0.0) e = std::max(e, value > 0.0 ? *rule.min / value : INFINITY);
    else e = std::max(e, unscaled);
  }
  return e;
}

WorstExcess WorstRuleExcess(const Spec& spec, const RunResult& run) {
  WorstExcess w;
  for (std::size_t i = 0; i < spec.rules.size(); ++i) {
    const double e = RuleExcess(spec.rules[i], RuleValue(spec.rules[i], run));
    if (i == 0 || e > w.excess) w.excess = e, w.rule_index = i;
  }
  return w;
}

Verdict Judge(const Spec& spec, const std::vector<RunRecord>& runs, bool counterexample) {
  PNEUMO_THROW_UNLESS(!runs.empty(), "Judge: no runs");
  Verdict v;
  v.runs = runs.size();
  v.counterexample = counterexample;
  for (const Rule& rule : spec.rules) {
    RuleOutcome o{rule, 0, 0.0, 0};
    // "Worst" is the largest value for a max-only rule, the smallest for a min-only rule, and
    // the largest violation in units of the limit for a two-sided one.
    double worst_badness = -INFINITY;
    for (const RunRecord& run : runs) {
      const double value = RuleValue(rule, run.result);
      if (!Meets(rule, value)) ++o.failures;
      double badness = 0.0;
      if (!std::isfinite(value)) badness = INFINITY;
      else if (rule.max && !rule.min) badness = value;
      else if (rule.min && !rule.max) badness = -value;
      else badness = std::max(value - *rule.max, *rule.min - value);
      if (badness > worst_badness) worst_badness = badness, o.worst_value = value, o.worst_index = run.sample.index;
    }
    v.rules.push_back(o);
  }
  for (const RunRecord& run : runs) {
    if (Passes(spec, run.result)) continue;
    ++v.failures;
    if (v.failing_indices.size() < 50) v.failing_indices.push_back(run.sample.index);
  }
  v.failure_probability_upper = ClopperPearsonUpper(v.failures, v.runs, spec.confidence);
  char line[200];
  if (v.failures > spec.max_failed_runs) {
    std::snprintf(line, sizeof line, "%zu of %zu runs break the spec (at most %zu allowed)",
                  v.failures, v.runs, spec.max_failed_runs);
    v.reasons.emplace_back(line);
  }
  if (v.failure_probability_upper > spec.max_failure_probability) {
    std::snprintf(line, sizeof line,
                  "the %.0f %% upper bound on the failure probability, %.4g, exceeds %.4g%s",
                  100.0 * spec.confidence, v.failure_probability_upper,
                  spec.max_failure_probability,
                  v.failures == 0 ? " (too few runs to show it)" : "");
    v.reasons.emplace_back(line);
  }
  if (counterexample && spec.fail_on_counterexample)
    v.reasons.emplace_back("the worst-case search found a plant in the box that breaks the spec");
  v.pass = v.reasons.empty();
  return v;
}

}  // namespace pneumo::validate

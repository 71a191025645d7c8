#include "pneumo/validate/validation_part.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/rig/rig_params.hpp"

#ifndef PNEUMO_VERSION
#define PNEUMO_VERSION "unknown"
#endif

namespace pneumo::validate {
namespace {

using nlohmann::json;

const std::string kTool = std::string("pneumo validate ") + PNEUMO_VERSION;

// A row's columns after "index": the Metrics members, then the end-stop flag.
constexpr std::array<const char*, 13> kColumns = {
    "index", "max_error_moves_m", "max_error_m", "steady_state_error_m", "rms_error_m", "du_rms_V",
    "u_total_variation_V_per_s", "vibration_rms_m_s", "saturated_fraction", "time_to_2sliding_s",
    "sliding_fraction", "samples", "stopped_at_end_stop"};

std::array<double*, 10> MetricFields(Metrics* m) {
  return {&m->max_error_moves_m, &m->max_error_m, &m->steady_state_error_m, &m->rms_error_m,
          &m->du_rms_V, &m->u_total_variation_V_per_s, &m->vibration_rms_m_s, &m->saturated_fraction,
          &m->time_to_2sliding_s, &m->sliding_fraction};
}

// nlohmann writes NaN and infinities as null: they travel as strings.
json Number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

model::FormatError Error(const std::string& path, const std::string& pointer, const std::string& what) {
  return model::FormatError(path + ": " + pointer + ": " + what);
}

double ReadNumber(const json& j, const std::string& path, const std::string& pointer) {
  if (j.is_number()) return j.get<double>();
  if (j == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (j == "inf") return std::numeric_limits<double>::infinity();
  if (j == "-inf") return -std::numeric_limits<double>::infinity();
  throw Error(path, pointer, "expected a number (or \"nan\", \"inf\", \"-inf\"), found " + j.dump());
}

std::size_t ReadCount(const json& j, const std::string& path, const std::string& pointer) {
  if (!j.is_number_unsigned()) throw Error(path, pointer, "expected a count (an integer >= 0), found " + j.dump());
  return j.get<std::size_t>();
}

const json& Field(const json& j, const char* key, const std::string& path, const std::string& pointer) {
  if (!j.is_object()) throw Error(path, pointer.empty() ? "/" : pointer, "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw Error(path, pointer + "/" + key, "missing");
  return *it;
}

std::string Short(const json& j) {
  std::string s = j.dump();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

}  // namespace

json PartSetup(const Scenario& scenario, const Spec& spec, const SamplingOptions& sampling,
               const std::string& box_source, const std::string& trajectory_source) {
  return {{"binds", model::BindingJson(scenario.gains)},
          {"plant", ToString(scenario.plant)},
          {"rig", scenario.plant == PlantKind::kRig ? rig::ToJson(scenario.rig) : json(nullptr)},
          {"trajectory", model::ToJson(scenario.trajectory)},
          {"trajectory_source", trajectory_source},
          {"box", model::ToJson(scenario.box)},
          {"box_source", box_source},
          {"spec", ToJson(spec)},
          {"sampling",
           {{"method", ToString(sampling.method)},
            {"random_runs", sampling.random_runs},
            {"corners", sampling.include_corners ? kCornerCount : 0},
            {"nominal", 1}}},
          {"seed", sampling.seed},
          {"runs", 1 + (sampling.include_corners ? kCornerCount : 0) + sampling.random_runs},
          {"model_max_step_s", scenario.model_max_step_s},
          {"rig_max_step_s", scenario.rig_max_step_s},
          {"metrics",
           {{"steady_window_s", scenario.metrics.steady_window_s},
            {"sliding_band_m_s", scenario.metrics.sliding_band_m_s},
            {"vibration_highpass_Hz", scenario.metrics.vibration_highpass_Hz}}}};
}

json PartToJson(const json& setup, const std::string& gains_file, const Shard& shard,
                const MonteCarloResult& runs) {
  json rows = json::array();
  for (const RunRecord& run : runs.runs) {
    Metrics m = run.result.metrics;
    json row = json::array({run.sample.index});
    for (double* x : MetricFields(&m)) row.push_back(Number(*x));
    row.push_back(m.samples);
    row.push_back(run.result.stopped_at_end_stop ? 1 : 0);
    rows.push_back(std::move(row));
  }
  return {{"schema", kPartSchema},
          {"tool", kTool},
          {"gains_file", gains_file},
          {"shard", {{"index", shard.index}, {"count", shard.count}}},
          {"setup", setup},
          {"threads", runs.threads},
          {"wall_time_s", runs.wall_time_s},
          {"columns", kColumns},
          {"results", std::move(rows)}};
}

ValidationPart ReadPart(const std::string& path) {
  const json j = model::ReadJsonFile(path);
  ValidationPart p;
  p.path = path;
  const json& schema = Field(j, "schema", path, "");
  if (schema != kPartSchema)
    throw Error(path, "/schema", "expected \"" + std::string(kPartSchema) + "\" (a part written by pneumo validate --shard), found " + Short(schema));
  const json& tool = Field(j, "tool", path, "");
  if (!tool.is_string()) throw Error(path, "/tool", "expected a string");
  p.tool = tool.get<std::string>();
  const json& gains_file = Field(j, "gains_file", path, "");
  if (!gains_file.is_string()) throw Error(path, "/gains_file", "expected a string");
  p.gains_file = gains_file.get<std::string>();
  const json& shard = Field(j, "shard", path, "");
  p.shard.index = ReadCount(Field(shard, "index", path, "/shard"), path, "/shard/index");
  p.shard.count = ReadCount(Field(shard, "count", path, "/shard"), path, "/shard/count");
  if (p.shard.count == 0 || p.shard.index >= p.shard.count)
    throw Error(path, "/shard", "expected 0 <= index < count, found " + Short(shard));
  p.setup = Field(j, "setup", path, "");
  if (!p.setup.is_object()) throw Error(path, "/setup", "expected an object");
  const json& threads = Field(j, "threads", path, "");
  if (!threads.is_number_unsigned() || threads.get<std::size_t>() > 1u << 20)
    throw Error(path, "/threads", "expected a thread count, found " + Short(threads));
  p.threads = threads.get<int>();
  const json& wall = Field(j, "wall_time_s", path, "");
  if (!wall.is_number() || !(wall.get<double>() >= 0)) throw Error(path, "/wall_time_s", "expected seconds >= 0");
  p.wall_time_s = wall.get<double>();
  if (Field(j, "columns", path, "") != json(kColumns))
    throw Error(path, "/columns", "expected " + json(kColumns).dump() + " (a part of another version?)");
  const json& rows = Field(j, "results", path, "");
  if (!rows.is_array()) throw Error(path, "/results", "expected an array");
  p.indices.reserve(rows.size());
  p.results.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string at = "/results/" + std::to_string(r);
    const json& row = rows[r];
    if (!row.is_array() || row.size() != kColumns.size())
      throw Error(path, at, "expected an array of " + std::to_string(kColumns.size()) + " values (columns)");
    p.indices.push_back(ReadCount(row[0], path, at + "/0"));
    RunResult result;
    std::size_t c = 1;
    for (double* x : MetricFields(&result.metrics)) {
      *x = ReadNumber(row[c], path, at + "/" + std::to_string(c));
      ++c;
    }
    result.metrics.samples = ReadCount(row[c], path, at + "/" + std::to_string(c));
    ++c;
    if (row[c] != 0 && row[c] != 1) throw Error(path, at + "/" + std::to_string(c), "expected 0 or 1");
    result.stopped_at_end_stop = row[c] == 1;
    p.results.push_back(result);
  }
  return p;
}

PartsSetup SetupOfParts(const std::vector<ValidationPart>& parts, const model::Gains& gains,
                        const std::string& gains_path) {
  PNEUMO_THROW_UNLESS(!parts.empty(), "SetupOfParts: needs parts");
  const ValidationPart& first = parts.front();
  for (const ValidationPart& p : parts) {
    if (p.tool != kTool)
      throw Error(p.path, "/tool", "written by " + p.tool + ", this is " + kTool +
                                       ": merge parts with the version that ran them");
    for (const auto& [key, value] : first.setup.items()) {
      const auto it = p.setup.find(key);
      if (it == p.setup.end()) throw Error(p.path, "/setup/" + key, "missing (" + first.path + " has it)");
      if (*it != value)
        throw Error(p.path, "/setup/" + key,
                    Short(*it) + " differs from " + first.path + "'s " + Short(value) +
                        ": the parts of one validation share the gains, plant, trajectory, box, spec, "
                        "seed, runs and sampling");
    }
    for (const auto& [key, value] : p.setup.items())
      if (!first.setup.contains(key))
        throw Error(p.path, "/setup/" + key, "not in " + first.path + " (parts of another version?)");
  }
  const json& s = first.setup;
  const std::string& path = first.path;
  const model::Binding binding = model::BindingFromJson(Field(s, "binds", path, "/setup"), path, "/setup/binds");
  if (binding.sha256 != model::BoundSha256(gains))
    throw Error(path, "/setup/binds",
                "the parts ran other gains than " + gains_path + " (their controller and model hash to " +
                    binding.sha256 + ", " + gains_path + "'s to " + model::BoundSha256(gains) +
                    "): merge them with the gains file the shards ran");
  PartsSetup out;
  Scenario& sc = out.scenario;
  sc.gains = gains;
  const json& plant = Field(s, "plant", path, "/setup");
  if (plant != "model" && plant != "rig") throw Error(path, "/setup/plant", "expected \"model\" or \"rig\"");
  sc.plant = plant == "rig" ? PlantKind::kRig : PlantKind::kModel;
  const json& rig = Field(s, "rig", path, "/setup");
  if (sc.plant == PlantKind::kRig) sc.rig = rig::RigParamsFromJson(rig, path + ": /setup/rig");
  sc.trajectory = model::TrajectoryFromJson(Field(s, "trajectory", path, "/setup"), path + ": /setup/trajectory");
  sc.box = model::BoxFromJson(Field(s, "box", path, "/setup"), path + ": /setup/box");
  const auto text = [&](const char* key) {
    const json& v = Field(s, key, path, "/setup");
    if (!v.is_string()) throw Error(path, std::string("/setup/") + key, "expected a string");
    return v.get<std::string>();
  };
  out.box_source = text("box_source");
  out.trajectory_source = text("trajectory_source");
  out.spec = SpecFromJson(Field(s, "spec", path, "/setup"), path + ": /setup/spec");
  const json& sampling = Field(s, "sampling", path, "/setup");
  const json& method = Field(sampling, "method", path, "/setup/sampling");
  if (!method.is_string()) throw Error(path, "/setup/sampling/method", "expected a string");
  try {
    out.sampling.method = ParseSamplingMethod(method.get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw Error(path, "/setup/sampling/method", e.what());
  }
  out.sampling.random_runs = ReadCount(Field(sampling, "random_runs", path, "/setup/sampling"), path, "/setup/sampling/random_runs");
  const std::size_t corners = ReadCount(Field(sampling, "corners", path, "/setup/sampling"), path, "/setup/sampling/corners");
  if (corners != 0 && corners != kCornerCount) throw Error(path, "/setup/sampling/corners", "expected 0 or 128");
  out.sampling.include_corners = corners == kCornerCount;
  const json& seed = Field(s, "seed", path, "/setup");
  if (!seed.is_number_unsigned()) throw Error(path, "/setup/seed", "expected an integer >= 0");
  out.sampling.seed = seed.get<std::uint64_t>();
  const auto number = [&](const json& o, const char* key, const std::string& at) {
    const json& v = Field(o, key, path, at);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0))
      throw Error(path, at + "/" + key, "expected a positive number");
    return v.get<double>();
  };
  sc.model_max_step_s = number(s, "model_max_step_s", "/setup");
  sc.rig_max_step_s = number(s, "rig_max_step_s", "/setup");
  const json& metrics = Field(s, "metrics", path, "/setup");
  sc.metrics.steady_window_s = number(metrics, "steady_window_s", "/setup/metrics");
  sc.metrics.sliding_band_m_s = number(metrics, "sliding_band_m_s", "/setup/metrics");
  sc.metrics.vibration_highpass_Hz = number(metrics, "vibration_highpass_Hz", "/setup/metrics");
  const std::size_t runs = ReadCount(Field(s, "runs", path, "/setup"), path, "/setup/runs");
  if (runs != 1 + corners + out.sampling.random_runs)
    throw Error(path, "/setup/runs", "does not match /setup/sampling");
  return out;
}

MonteCarloResult MergeParts(const std::vector<ValidationPart>& parts, const SamplePlan& plan) {
  PNEUMO_THROW_UNLESS(!parts.empty(), "MergeParts: needs parts");
  const std::size_t count = parts.front().shard.count;
  std::vector<const ValidationPart*> by_shard(count, nullptr);
  for (const ValidationPart& p : parts) {
    if (p.shard.count != count)
      throw Error(p.path, "/shard/count",
                  "shard " + std::to_string(p.shard.index) + "/" + std::to_string(p.shard.count) + ", but " +
                      parts.front().path + " is one of " + std::to_string(count) + " shards");
    if (const ValidationPart* twice = by_shard[p.shard.index])
      throw Error(p.path, "/shard", "shard " + std::to_string(p.shard.index) + "/" + std::to_string(count) +
                                        " twice: " + twice->path + " is the same shard");
    by_shard[p.shard.index] = &p;
  }
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < count; ++k)
    if (!by_shard[k]) missing.push_back(std::to_string(k) + "/" + std::to_string(count));
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 10; ++k) list += (k ? ", " : "") + missing[k];
    if (missing.size() > 10) list += ", ...";
    throw std::invalid_argument("--merge: " + std::to_string(missing.size()) + " of " + std::to_string(count) +
                                " shards missing: " + list + " (every shard K/" + std::to_string(count) +
                                ", K = 0 ... " + std::to_string(count - 1) + ", must be merged)");
  }
  MonteCarloResult out;
  const std::size_t n = plan.size();
  out.runs.resize(n);
  for (const ValidationPart& p : parts) {
    const std::size_t expected = p.shard.index < n ? (n - p.shard.index + count - 1) / count : 0;
    for (std::size_t r = 0; r < p.indices.size(); ++r)
      if (p.indices[r] != p.shard.index + r * count)
        throw Error(p.path, "/results/" + std::to_string(r) + "/0",
                    "sample " + std::to_string(p.indices[r]) + ", expected " +
                        std::to_string(p.shard.index + r * count) + " (shard " + std::to_string(p.shard.index) +
                        "/" + std::to_string(count) + " holds the samples i with i mod " +
                        std::to_string(count) + " = " + std::to_string(p.shard.index) + ", in order)");
    if (p.indices.size() != expected)
      throw Error(p.path, "/results", std::to_string(p.indices.size()) + " samples, shard " +
                                          std::to_string(p.shard.index) + "/" + std::to_string(count) + " of " +
                                          std::to_string(n) + " runs has " + std::to_string(expected));
    for (std::size_t r = 0; r < p.indices.size(); ++r) out.runs[p.indices[r]] = {plan.At(p.indices[r]), p.results[r]};
    out.threads += p.threads;
    out.wall_time_s = std::max(out.wall_time_s, p.wall_time_s);
  }
  return out;
}

}  // namespace pneumo::validate

#include "pneumo/model/validation_block.hpp"

#include "json_fields.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {

ValidationBlock ValidationFromJson(const nlohmann::json& block, const std::string& file) {
  const detail::JsonObject o(block, file, "/validation");
  ValidationBlock v;
  v.passed = o.Bool("passed");
  v.plant = o.String("plant");
  if (v.plant != "model" && v.plant != "rig")
    o.Fail("plant", "expected \"model\" or \"rig\", found \"" + v.plant + "\"");
  v.runs = o.Count("runs");
  v.seed = o.Count("seed");
  const detail::JsonObject sampling = o.Object("sampling");
  v.sampling_method = sampling.String("method");
  v.random_runs = sampling.Count("random_runs");
  v.box = BoxFromJson(o.Object("box").value(), file, o.Path("box"));
  v.box_source = o.String("box_source");
  const detail::JsonObject verdict = o.Object("verdict");
  // `passed` is the one the gate reads; a block whose two answers differ says nothing.
  if (verdict.Bool("pass") != v.passed)
    verdict.Fail("pass", "differs from /validation/passed: the block contradicts itself");
  v.failures = verdict.Count("failures");
  v.failure_probability_upper = verdict.InRange("failure_probability_upper", 0.0, 1.0);
  if (o.Has("trajectory"))
    v.trajectory = TrajectoryFromJson(o.Object("trajectory").value(), file + ": " + o.Path("trajectory"));
  if (o.Has("binds")) v.binds = BindingFromJson(o.Object("binds").value(), file, o.Path("binds"));
  return v;
}

std::optional<ValidationBlock> ValidationOf(const Gains& gains, const std::string& file) {
  if (gains.validation.is_null()) return std::nullopt;
  return ValidationFromJson(gains.validation, file);
}

}  // namespace pneumo::model

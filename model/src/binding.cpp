#include "pneumo/model/binding.hpp"

#include <cstdio>

#include "json_fields.hpp"
#include "pneumo/model/canonical_json.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/sha256.hpp"

namespace pneumo::model {
namespace {

const std::vector<std::string> kCovers = {"controller", "model"};

// What the block's verb is, for messages: "certified", "validated".
std::string Verb(const std::string& block) {
  return block == "certificate" ? "certification" : block;
}

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

// The controller settings that differ between the block's record and the file, in words.
std::string EditedSettings(const ControllerSettings& recorded, const ControllerSettings& now,
                           const std::string& block) {
  std::string out;
  const auto compare = [&](const char* name, double then, double current) {
    if (then == current) return;
    if (!out.empty()) out += ", ";
    out += std::string(name) + " was edited after " + Verb(block) + " (the block was computed for " +
           Number(then) + ", the file has " + Number(current) + ")";
  };
  compare("alpha_m", recorded.alpha_m, now.alpha_m);
  compare("alpha_M", recorded.alpha_M, now.alpha_M);
  compare("lambda_per_s", recorded.lambda_per_s, now.lambda_per_s);
  compare("sample_time_s", recorded.sample_time_s, now.sample_time_s);
  compare("u_max_V", recorded.u_max_V, now.u_max_V);
  if (recorded.law != now.law && out.empty()) out = "the law was edited after " + Verb(block);
  return out;
}

}  // namespace

std::string BoundBytes(const Gains& gains) {
  nlohmann::json model = ToJson(gains.model);
  model.erase("fit");  // documentation of the model, read by no stage
  model.erase("provenance");
  return CanonicalJson({{"controller", ToJson(gains.controller)}, {"model", model}});
}

std::string BoundSha256(const Gains& gains) { return Sha256Hex(BoundBytes(gains)); }

nlohmann::json BindingJson(const Gains& gains) {
  return {{"sha256", BoundSha256(gains)}, {"covers", kCovers}, {"controller", ToJson(gains.controller)}};
}

Binding BindingFromJson(const nlohmann::json& j, const std::string& file, const std::string& pointer) {
  const detail::JsonObject o(j, file, pointer);
  Binding b;
  b.sha256 = o.String("sha256");
  const bool hex = b.sha256.size() == 64 &&
                   b.sha256.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (!hex) o.Fail("sha256", "expected 64 lowercase hex digits, found \"" + b.sha256 + "\"");
  const nlohmann::json& covers = o.Array("covers");
  for (const nlohmann::json& c : covers) {
    if (!c.is_string()) o.Fail("covers", "expected an array of strings");
    b.covers.push_back(c.get<std::string>());
  }
  if (b.covers != kCovers)
    o.Fail("covers", "expected [\"controller\", \"model\"] (what this version hashes), found " + covers.dump());
  b.controller = ControllerFromJson(o.Object("controller").value(), file, o.Path("controller"));
  return b;
}

std::string BindingProblem(const std::optional<Binding>& binding, const Gains& gains,
                           const std::string& block) {
  if (!binding) {
    return "/" + block + "/binds: missing: the block does not say which gains it was computed for "
           "(written before binding, by hand, or forged)";
  }
  const std::string now = BoundSha256(gains);
  if (binding->sha256 == now) return {};
  std::string what = EditedSettings(binding->controller, gains.controller, block);
  if (what.empty()) what = "the embedded model was edited after " + Verb(block);
  return "/" + block + "/binds: " + what + ": the " + block + " block binds sha256 " +
         binding->sha256 + ", the gains hash to " + now;
}

}  // namespace pneumo::model

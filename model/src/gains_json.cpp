#include "json_fields.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/validation_block.hpp"

namespace pneumo::model {

ControllerSettings ControllerFromJson(const nlohmann::json& j, const std::string& name,
                                      const std::string& pointer) {
  const detail::JsonObject controller(j, name, pointer);
  ControllerSettings c;
  c.law = controller.String("law");
  if (c.law != "twisting") {
    controller.Fail("law", "expected \"twisting\", found \"" + c.law + "\"");
  }
  // alpha_m < alpha_M is a condition of the law (checked with the certificate), not of the file.
  c.alpha_m = controller.Positive("alpha_m");
  c.alpha_M = controller.Positive("alpha_M");
  c.lambda_per_s = controller.Positive("lambda_per_s");
  // alpha / B0 is a voltage: with B0 of the order of 10 m/s^3 per V (physics.md 8) an alpha of
  // 1e9 m/s^3 asks 1e8 V. lambda above 1e5 /s puts the sliding surface's time constant below
  // the shortest sample time, 0.1 ms.
  (void)controller.Within("alpha_m", 0.0, 1e9, "at most 1e9 m/s^3");
  (void)controller.Within("alpha_M", 0.0, 1e9, "at most 1e9 m/s^3");
  (void)controller.Within("lambda_per_s", 0.0, 1e5, "at most 1e5 /s");
  // What a pneumatic servo loop can mean: 0.1 ms to 1 s per sample (1e-9 s would make a
  // simulation run forever, 1e300 s one sample), inputs up to 1 kV.
  c.sample_time_s = controller.InRange("sample_time_s", 1e-4, 1.0);
  c.u_max_V = controller.InRange("u_max_V", 1e-3, 1000.0);
  return c;
}

nlohmann::json ToJson(const ControllerSettings& c) {
  return {{"law", c.law},
          {"alpha_m", c.alpha_m},
          {"alpha_M", c.alpha_M},
          {"lambda_per_s", c.lambda_per_s},
          {"sample_time_s", c.sample_time_s},
          {"u_max_V", c.u_max_V}};
}

Gains GainsFromJson(const nlohmann::json& j, const std::string& name) {
  const detail::JsonObject root(j, name, "");
  root.ExpectSchema("pneumo.gains/1");
  Gains g;
  g.controller = ControllerFromJson(root.Object("controller").value(), name, "/controller");
  g.model = ModelFromJson(root.Object("model").value(), name, "/model");
  g.certificate = root.Verbatim("certificate");
  g.validation = root.Verbatim("validation");
  g.tuning = root.Verbatim("tuning");
  // The blocks stay verbatim (later stages write many fields the runtime never reads), but a
  // block that is there must be well formed: read once here so a bad one fails at load.
  if (!g.certificate.is_null()) (void)CertificateFromJson(g.certificate, name);
  if (!g.validation.is_null()) (void)ValidationFromJson(g.validation, name);
  return g;
}

nlohmann::json ToJson(const Gains& g) {
  nlohmann::json j = {{"schema", "pneumo.gains/1"},
                      {"controller", ToJson(g.controller)},
                      {"model", ToJson(g.model)}};
  if (!g.certificate.is_null()) j["certificate"] = g.certificate;
  if (!g.validation.is_null()) j["validation"] = g.validation;
  if (!g.tuning.is_null()) j["tuning"] = g.tuning;
  return j;
}

}  // namespace pneumo::model

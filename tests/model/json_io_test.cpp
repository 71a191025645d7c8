#include "pneumo/model/json_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "pneumo/model/errors.hpp"
#include "support/gains_blocks.hpp"

namespace pneumo::model {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using json = nlohmann::json;

auto Throws(const std::string& a, const std::string& b = "") {
  return ThrowsMessage<FormatError>(::testing::AllOf(HasSubstr(a), HasSubstr(b)));
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

class JsonFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pneumo_json_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& file, const std::string& text) const {
    const std::string path = (dir_ / file).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string PathOf(const std::string& file) const { return (dir_ / file).string(); }

  std::filesystem::path dir_;
};

// The model of formats.md with numbers filled in.
json ExampleModel() {
  return json::parse(R"({
    "schema": "pneumo.model/1",
    "geometry": {
      "area_P_m2": 8.0425e-4, "area_N_m2": 4.9009e-4,
      "dead_volume_P_m3": 2.0e-5, "dead_volume_N_m3": 2.0e-5,
      "stroke_m": 0.5
    },
    "gas": { "polytropic_k": 1.2, "r_J_per_kg_K": 287.0, "temperature_K": 293.15 },
    "flow": {
      "pressure_variable": "bar",
      "P": { "phi_kg_per_s": [1e-4, -2e-5, 3e-6], "psi_pos_kg_per_s_V": [1e-3, -1e-4],
             "psi_neg_kg_per_s_V": [2e-4, 1e-4] },
      "N": { "phi_kg_per_s": [2e-4], "psi_pos_kg_per_s_V": [1e-3, -1e-4, 1e-6, 1e-8],
             "psi_neg_kg_per_s_V": [3e-4, 1e-4] }
    },
    "mechanics": {
      "mass_kg": 27.0, "viscous_N_s_per_m": 80.0, "dry_friction_N": 30.0, "external_force_N": 31.4
    },
    "supply_pressure_Pa": 700000, "exhaust_pressure_Pa": 100000
  })");
}

Model AwkwardModel() {
  Model m = ModelFromJson(ExampleModel(), "example");
  m.geometry.area_P_m2 = 1.0 / 3.0 * 1e-3;
  m.geometry.dead_volume_N_m3 = 0.0;
  m.gas.temperature_K = 293.15 + 1e-13;
  m.flow.P.phi_kg_per_s = {0.1 + 0.2, -std::numeric_limits<double>::denorm_min(), 1e-300};
  m.mechanics.external_force_N = -31.4 / 7.0;
  m.mechanics.dry_friction_N = 0.0;
  m.fit = {{"rms_y_m", 1.5e-4}, {"logs", {"a.csv", "b.csv"}}};
  m.provenance = {{"sha256", "abc"}};
  return m;
}

void ExpectSameModel(const Model& a, const Model& b) {
  EXPECT_TRUE(SameBits(a.geometry.area_P_m2, b.geometry.area_P_m2));
  EXPECT_TRUE(SameBits(a.geometry.area_N_m2, b.geometry.area_N_m2));
  EXPECT_TRUE(SameBits(a.geometry.dead_volume_P_m3, b.geometry.dead_volume_P_m3));
  EXPECT_TRUE(SameBits(a.geometry.dead_volume_N_m3, b.geometry.dead_volume_N_m3));
  EXPECT_TRUE(SameBits(a.geometry.stroke_m, b.geometry.stroke_m));
  EXPECT_TRUE(SameBits(a.gas.polytropic_k, b.gas.polytropic_k));
  EXPECT_TRUE(SameBits(a.gas.r_J_per_kg_K, b.gas.r_J_per_kg_K));
  EXPECT_TRUE(SameBits(a.gas.temperature_K, b.gas.temperature_K));
  for (auto chamber : {&ChamberFlow::phi_kg_per_s,
                       &ChamberFlow::psi_pos_kg_per_s_V,
                       &ChamberFlow::psi_neg_kg_per_s_V}) {
    EXPECT_TRUE(SameBits(a.flow.P.*chamber, b.flow.P.*chamber));
    EXPECT_TRUE(SameBits(a.flow.N.*chamber, b.flow.N.*chamber));
  }
  EXPECT_TRUE(SameBits(a.mechanics.mass_kg, b.mechanics.mass_kg));
  EXPECT_TRUE(SameBits(a.mechanics.viscous_N_s_per_m, b.mechanics.viscous_N_s_per_m));
  EXPECT_TRUE(SameBits(a.mechanics.dry_friction_N, b.mechanics.dry_friction_N));
  EXPECT_TRUE(SameBits(a.mechanics.external_force_N, b.mechanics.external_force_N));
  EXPECT_TRUE(SameBits(a.supply_pressure_Pa, b.supply_pressure_Pa));
  EXPECT_TRUE(SameBits(a.exhaust_pressure_Pa, b.exhaust_pressure_Pa));
  EXPECT_EQ(a.fit, b.fit);
  EXPECT_EQ(a.provenance, b.provenance);
}

std::set<std::string> Keys(const json& j) {
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  return keys;
}

// ----- pneumo.model/1

TEST(ModelJson, ReadsTheFormatsMdExample) {
  const Model m = ModelFromJson(ExampleModel(), "model.json");
  EXPECT_EQ(m.geometry.area_P_m2, 8.0425e-4);
  EXPECT_EQ(m.geometry.stroke_m, 0.5);
  EXPECT_EQ(m.gas.polytropic_k, 1.2);
  EXPECT_EQ(m.flow.P.phi_kg_per_s, (std::vector<double>{1e-4, -2e-5, 3e-6}));
  EXPECT_EQ(m.flow.N.phi_kg_per_s, (std::vector<double>{2e-4}));
  EXPECT_EQ(m.flow.N.psi_pos_kg_per_s_V.size(), 4u);
  EXPECT_EQ(m.mechanics.mass_kg, 27.0);
  EXPECT_EQ(m.mechanics.external_force_N, 31.4);
  EXPECT_EQ(m.supply_pressure_Pa, 700000.0);
  EXPECT_EQ(m.exhaust_pressure_Pa, 100000.0);
  EXPECT_TRUE(m.fit.is_null());
  EXPECT_TRUE(m.provenance.is_null());
}

TEST(ModelJson, RoundTripsBitwise) {
  const Model in = AwkwardModel();
  // Through text, as a file would.
  const Model out = ModelFromJson(json::parse(ToJson(in).dump(2)), "round.json");
  ExpectSameModel(in, out);
}

TEST(ModelJson, WritesExactlyTheFormatsMdKeys) {
  Model m = ModelFromJson(ExampleModel(), "model.json");
  const json j = ToJson(m);
  EXPECT_EQ(Keys(j), Keys(ExampleModel()));
  for (const char* block : {"geometry", "gas", "flow", "mechanics"}) {
    EXPECT_EQ(Keys(j[block]), Keys(ExampleModel()[block])) << block;
  }
  EXPECT_EQ(Keys(j["flow"]["P"]), Keys(ExampleModel()["flow"]["P"]));
  EXPECT_EQ(j["schema"], "pneumo.model/1");
  EXPECT_EQ(j["flow"]["pressure_variable"], "bar");
  EXPECT_FALSE(j.contains("fit"));
  EXPECT_FALSE(j.contains("provenance"));
}

TEST(ModelJson, KeepsFitAndProvenanceVerbatim) {
  json j = ExampleModel();
  j["fit"] = {{"covariance", {{1.0, 0.1}, {0.1, 2.0}}}, {"note", "ok"}};
  j["provenance"] = {{"logs", {{{"path", "a.csv"}, {"sha256", "00ff"}}}}};
  const Model m = ModelFromJson(j, "model.json");
  EXPECT_EQ(m.fit, j["fit"]);
  EXPECT_EQ(m.provenance, j["provenance"]);
  EXPECT_EQ(ToJson(m), j);
}

TEST(ModelJson, IgnoresUnknownKeys) {
  json j = ExampleModel();
  j["comment"] = "hand edited";
  j["geometry"]["rod_diameter_m"] = 0.02;
  EXPECT_NO_THROW(ModelFromJson(j, "model.json"));
}

TEST(ModelJson, ReportsEveryMissingKeyWithItsPath) {
  const std::vector<std::string> required = {
      "/schema",
      "/geometry",
      "/geometry/area_P_m2",
      "/geometry/area_N_m2",
      "/geometry/dead_volume_P_m3",
      "/geometry/dead_volume_N_m3",
      "/geometry/stroke_m",
      "/gas/polytropic_k",
      "/gas/r_J_per_kg_K",
      "/gas/temperature_K",
      "/flow/pressure_variable",
      "/flow/P",
      "/flow/N/phi_kg_per_s",
      "/flow/P/psi_pos_kg_per_s_V",
      "/flow/N/psi_neg_kg_per_s_V",
      "/mechanics/mass_kg",
      "/mechanics/viscous_N_s_per_m",
      "/mechanics/dry_friction_N",
      "/mechanics/external_force_N",
      "/supply_pressure_Pa",
      "/exhaust_pressure_Pa",
  };
  for (const std::string& path : required) {
    SCOPED_TRACE(path);
    json j = ExampleModel();
    const json::json_pointer pointer(path);
    j[pointer.parent_pointer()].erase(pointer.back());
    EXPECT_THAT([&] { ModelFromJson(j, "model.json"); },
                Throws("model.json: " + path + ": missing required"));
  }
}

TEST(ModelJson, NamesTheMissingNumber) {
  json j = ExampleModel();
  j["geometry"].erase("area_P_m2");
  EXPECT_THAT([&] { ModelFromJson(j, "model.json"); },
              Throws("model.json: /geometry/area_P_m2: missing required number"));
}

TEST(ModelJson, PrefixesThePointerOfAnEmbeddedModel) {
  json j = ExampleModel();
  j["gas"].erase("r_J_per_kg_K");
  EXPECT_THAT([&] { ModelFromJson(j, "gains.json", "/model"); },
              Throws("gains.json: /model/gas/r_J_per_kg_K: missing"));
}

TEST(ModelJson, RejectsWrongTypes) {
  json j = ExampleModel();
  j["mechanics"]["mass_kg"] = "27";
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("m.json: /mechanics/mass_kg: expected a number, found string"));
  j = ExampleModel();
  j["gas"] = json::array({1.2});
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); }, Throws("m.json: /gas: expected an object"));
  j = ExampleModel();
  j["geometry"]["stroke_m"] = true;
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); }, Throws("/geometry/stroke_m", "boolean"));
  EXPECT_THAT([&] { ModelFromJson(json::array(), "m.json"); },
              Throws("m.json: expected an object"));
}

TEST(ModelJson, RejectsAnotherSchemaShowingWhatItFound) {
  json j = ExampleModel();
  j["schema"] = "pneumo.model/2";
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("m.json: /schema: expected \"pneumo.model/1\"", "\"pneumo.model/2\""));
}

TEST(ModelJson, RejectsNonFiniteNumbers) {
  json j = ExampleModel();
  j["mechanics"]["external_force_N"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); }, Throws("/mechanics/external_force_N", "finite"));
  j = ExampleModel();
  j["flow"]["P"]["phi_kg_per_s"][1] = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); }, Throws("/flow/P/phi_kg_per_s/1", "finite"));
}

TEST(ModelJson, RejectsUnphysicalValues) {
  const std::vector<std::pair<std::string, double>> bad = {
      {"/geometry/area_P_m2", 0.0},
      {"/geometry/area_N_m2", -1e-4},
      {"/geometry/dead_volume_P_m3", -1e-9},
      {"/geometry/stroke_m", 0.0},
      {"/gas/polytropic_k", 0.99},
      {"/gas/polytropic_k", 1.7},
      {"/gas/r_J_per_kg_K", 0.0},
      {"/gas/temperature_K", -5.0},
      {"/mechanics/mass_kg", 0.0},
      {"/mechanics/viscous_N_s_per_m", -1.0},
      {"/mechanics/dry_friction_N", -0.1},
      {"/exhaust_pressure_Pa", 0.0},
      {"/supply_pressure_Pa", 100000.0},
  };
  for (const auto& [path, value] : bad) {
    SCOPED_TRACE(path);
    json j = ExampleModel();
    j[json::json_pointer(path)] = value;
    EXPECT_THAT([&] { ModelFromJson(j, "m.json"); }, Throws("m.json: " + path + ": must be"));
  }
}

TEST(ModelJson, AcceptsTheLimitsOfThePolytropicExponent) {
  json j = ExampleModel();
  j["gas"]["polytropic_k"] = 1.0;
  EXPECT_NO_THROW(ModelFromJson(j, "m.json"));
  j["gas"]["polytropic_k"] = 1.67;
  EXPECT_NO_THROW(ModelFromJson(j, "m.json"));
}

TEST(ModelJson, RequiresPressureVariableInBar) {
  json j = ExampleModel();
  j["flow"]["pressure_variable"] = "Pa";
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("/flow/pressure_variable: expected \"bar\"", "\"Pa\""));
}

TEST(ModelJson, RejectsBadPolynomials) {
  json j = ExampleModel();
  j["flow"]["N"]["psi_neg_kg_per_s_V"] = json::array();
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("/flow/N/psi_neg_kg_per_s_V", "non-empty array"));
  j = ExampleModel();
  j["flow"]["P"]["phi_kg_per_s"] = 1e-4;
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("/flow/P/phi_kg_per_s", "expected an array"));
  j = ExampleModel();
  j["flow"]["P"]["psi_pos_kg_per_s_V"][1] = "x";
  EXPECT_THAT([&] { ModelFromJson(j, "m.json"); },
              Throws("/flow/P/psi_pos_kg_per_s_V/1: expected a number"));
}

// ----- pneumo.box/1

json ExampleBox() {
  return json::parse(R"({
    "schema": "pneumo.box/1",
    "viscous_rel": 0.20, "dry_friction_rel": 0.90, "phi_rel": 0.15, "psi_rel": 0.05,
    "mass_rel": 0.50, "dry_friction_rate_N_per_s": 2000.0
  })");
}

TEST(BoxJson, ReadsTableIOfThePaper) {
  const UncertaintyBox box = BoxFromJson(ExampleBox(), "box.json");
  EXPECT_EQ(box.viscous_rel, 0.20);
  EXPECT_EQ(box.dry_friction_rel, 0.90);
  EXPECT_EQ(box.phi_rel, 0.15);
  EXPECT_EQ(box.psi_rel, 0.05);
  EXPECT_EQ(box.mass_rel, 0.50);
  EXPECT_EQ(box.dry_friction_rate_N_per_s, 2000.0);
}

TEST(BoxJson, RoundTripsBitwiseWithTheFormatsMdKeys) {
  UncertaintyBox in;
  in.phi_rel = 0.1 + 0.2 - 0.15;
  in.mass_rel = 1.0 / 3.0;
  const json j = ToJson(in);
  EXPECT_EQ(Keys(j), Keys(ExampleBox()));
  const UncertaintyBox out = BoxFromJson(json::parse(j.dump()), "box.json");
  EXPECT_TRUE(SameBits(out.phi_rel, in.phi_rel));
  EXPECT_TRUE(SameBits(out.mass_rel, in.mass_rel));
  EXPECT_TRUE(SameBits(out.viscous_rel, in.viscous_rel));
  EXPECT_TRUE(SameBits(out.dry_friction_rel, in.dry_friction_rel));
  EXPECT_TRUE(SameBits(out.psi_rel, in.psi_rel));
  EXPECT_TRUE(SameBits(out.dry_friction_rate_N_per_s, in.dry_friction_rate_N_per_s));
  EXPECT_EQ(out.phi_abs_kg_per_s, 0.0);
}

TEST(BoxJson, WritesTheAbsoluteLeakageBoundOnlyWhenItIsNonZeroAndRoundTripsIt) {
  UncertaintyBox in;
  in.phi_abs_kg_per_s = 1.0 / 3.0 * 1e-4;
  const json j = ToJson(in);
  ASSERT_TRUE(j.contains("phi_abs_kg_per_s"));
  EXPECT_TRUE(SameBits(BoxFromJson(json::parse(j.dump()), "box.json").phi_abs_kg_per_s,
                       in.phi_abs_kg_per_s));
  EXPECT_FALSE(ToJson(UncertaintyBox{}).contains("phi_abs_kg_per_s"));
}

TEST(BoxJson, ReportsMissingKeysWithTheirPath) {
  for (const char* key : {"viscous_rel",
                          "dry_friction_rel",
                          "phi_rel",
                          "psi_rel",
                          "mass_rel",
                          "dry_friction_rate_N_per_s"}) {
    json j = ExampleBox();
    j.erase(key);
    EXPECT_THAT([&] { BoxFromJson(j, "box.json"); },
                Throws("box.json: /" + std::string(key) + ": missing required number"));
  }
}

TEST(BoxJson, RejectsRelativeBoundsOutsideTheirRange) {
  json j = ExampleBox();
  j["phi_rel"] = 1.0;
  EXPECT_THAT([&] { BoxFromJson(j, "box.json"); }, Throws("/phi_rel: must be in [0, 1)"));
  j = ExampleBox();
  j["mass_rel"] = -0.1;
  EXPECT_THAT([&] { BoxFromJson(j, "box.json"); }, Throws("/mass_rel"));
  j = ExampleBox();
  j["dry_friction_rel"] = 1.0;  // friction may vanish entirely
  EXPECT_NO_THROW(BoxFromJson(j, "box.json"));
  j["dry_friction_rel"] = 1.5;
  EXPECT_THAT([&] { BoxFromJson(j, "box.json"); }, Throws("/dry_friction_rel: must be in [0, 1]"));
  j = ExampleBox();
  j["dry_friction_rate_N_per_s"] = -1.0;
  EXPECT_THAT([&] { BoxFromJson(j, "box.json"); }, Throws("/dry_friction_rate_N_per_s"));
  j = ExampleBox();
  j["schema"] = "pneumo.model/1";
  EXPECT_THAT([&] { BoxFromJson(j, "box.json"); }, Throws("/schema", "pneumo.box/1"));
}

TEST(BoxJson, PrefixesThePointerOfAnEmbeddedBox) {
  json j = ExampleBox();
  j.erase("psi_rel");
  EXPECT_THAT([&] { BoxFromJson(j, "gains.json", "/certificate/box"); },
              Throws("gains.json: /certificate/box/psi_rel"));
}

// ----- pneumo.gains/1

json ExampleGains() {
  return {{"schema", "pneumo.gains/1"},
          {"controller",
           {{"law", "twisting"},
            {"alpha_m", 200.0},
            {"alpha_M", 7000.0},
            {"lambda_per_s", 15.0},
            {"sample_time_s", 0.004},
            {"u_max_V", 10.0}}},
          {"model", ExampleModel()}};
}

TEST(GainsJson, ReadsControllerAndEmbeddedModel) {
  const Gains g = GainsFromJson(ExampleGains(), "gains.json");
  EXPECT_EQ(g.controller.law, "twisting");
  EXPECT_EQ(g.controller.alpha_m, 200.0);
  EXPECT_EQ(g.controller.alpha_M, 7000.0);
  EXPECT_EQ(g.controller.lambda_per_s, 15.0);
  EXPECT_EQ(g.controller.sample_time_s, 0.004);
  EXPECT_EQ(g.controller.u_max_V, 10.0);
  EXPECT_EQ(g.model.mechanics.mass_kg, 27.0);
  EXPECT_TRUE(g.certificate.is_null());
  EXPECT_TRUE(g.validation.is_null());
}

TEST(GainsJson, RoundTripsWithCertificateAndValidation) {
  Gains in;
  in.controller.alpha_m = 200.0 / 3.0;
  in.controller.alpha_M = 7000.0 + 1e-9;
  in.controller.lambda_per_s = 15.0;
  in.model = AwkwardModel();
  in.certificate = test::CertificateFor(in);
  in.certificate["details"] = {{"witness", "kept as it is"}};
  in.validation = test::ValidationFor(in);
  in.validation["aggregates"] = {{"max_error_m", {{"p50", 1e-4}}}};
  const json j = ToJson(in);
  EXPECT_EQ(Keys(j),
            (std::set<std::string>{"schema", "controller", "model", "certificate", "validation"}));
  const Gains out = GainsFromJson(json::parse(j.dump(2)), "gains.json");
  EXPECT_EQ(out.controller.law, in.controller.law);
  EXPECT_TRUE(SameBits(out.controller.alpha_m, in.controller.alpha_m));
  EXPECT_TRUE(SameBits(out.controller.alpha_M, in.controller.alpha_M));
  EXPECT_TRUE(SameBits(out.controller.lambda_per_s, in.controller.lambda_per_s));
  EXPECT_TRUE(SameBits(out.controller.sample_time_s, in.controller.sample_time_s));
  EXPECT_TRUE(SameBits(out.controller.u_max_V, in.controller.u_max_V));
  ExpectSameModel(in.model, out.model);
  EXPECT_EQ(out.certificate, in.certificate);
  EXPECT_EQ(out.validation, in.validation);
}

TEST(GainsJson, LeavesOutAbsentOptionalBlocks) {
  const json j = ToJson(GainsFromJson(ExampleGains(), "gains.json"));
  EXPECT_FALSE(j.contains("certificate"));
  EXPECT_FALSE(j.contains("validation"));
  EXPECT_EQ(j, ExampleGains());
}

TEST(GainsJson, ReportsTheEmbeddedModelsPath) {
  json j = ExampleGains();
  j["model"]["geometry"].erase("area_P_m2");
  EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); },
              Throws("gains.json: /model/geometry/area_P_m2: missing required number"));
  j = ExampleGains();
  j.erase("model");
  EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); }, Throws("gains.json: /model: missing"));
}

TEST(GainsJson, RefusesASampleTimeNoServoLoopCanMean) {
  // 1e-9 s made simulate and validate run forever; 1e300 s ran one sample and reported zeros.
  for (double Ts : {1e-9, 1e300}) {
    json j = ExampleGains();
    j["controller"]["sample_time_s"] = Ts;
    EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); },
                Throws("gains.json: /controller/sample_time_s: must be in [1e-04, 1]"));
  }
  json j = ExampleGains();
  j["controller"]["u_max_V"] = 1e300;
  EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); }, Throws("gains.json: /controller/u_max_V: must be in"));
}

TEST(GainsJson, RejectsAnotherLaw) {
  json j = ExampleGains();
  j["controller"]["law"] = "super-twisting";
  EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); },
              Throws("/controller/law: expected \"twisting\"", "super-twisting"));
}

TEST(GainsJson, RejectsNonPositiveControllerSettings) {
  for (const char* key : {"alpha_m", "alpha_M", "lambda_per_s", "sample_time_s", "u_max_V"}) {
    json j = ExampleGains();
    j["controller"][key] = 0.0;
    // The gains must be positive; the sample time and the input limit have physical ranges.
    const bool ranged = std::string(key) == "sample_time_s" || std::string(key) == "u_max_V";
    EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); },
                Throws("gains.json: /controller/" + std::string(key) + (ranged ? ": must be in [" : ": must be > 0")));
    j["controller"].erase(key);
    EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); },
                Throws("gains.json: /controller/" + std::string(key) + ": missing"));
  }
}

TEST(GainsJson, DoesNotCheckTheTwistingCondition) {
  json j = ExampleGains();
  j["controller"]["alpha_m"] = 8000.0;  // > alpha_M: a matter for the law's own checks
  EXPECT_NO_THROW(GainsFromJson(j, "gains.json"));
}

TEST(GainsJson, RejectsAnotherSchema) {
  json j = ExampleGains();
  j["schema"] = "pneumo.gains/0";
  EXPECT_THAT([&] { GainsFromJson(j, "gains.json"); }, Throws("/schema", "pneumo.gains/0"));
}

// ----- pneumo.trajectory/1

json ExampleTrajectory() {
  return json::parse(R"({"schema":"pneumo.trajectory/1","initial_position_m":-0.125,
    "segments":[{"hold_s":1.0},{"move_to_m":0.125,"duration_s":0.78125},{"hold_s":1.0},
                {"move_to_m":-0.125,"duration_s":0.78125},{"hold_s":1.0}]})");
}

TEST(TrajectoryFile, ReadsHoldsAndMoves) {
  const Trajectory t = TrajectoryFromJson(ExampleTrajectory(), "traj.json");
  EXPECT_EQ(t.initial_position_m(), -0.125);
  ASSERT_EQ(t.segments().size(), 5u);
  EXPECT_EQ(t.segments()[0].kind, Segment::Kind::kHold);
  EXPECT_EQ(t.segments()[0].duration_s, 1.0);
  EXPECT_EQ(t.segments()[1].kind, Segment::Kind::kMove);
  EXPECT_EQ(t.segments()[1].to_m, 0.125);
  EXPECT_EQ(t.segments()[1].duration_s, 0.78125);
  EXPECT_DOUBLE_EQ(t.duration_s(), 3.0 + 2 * 0.78125);
}

TEST(TrajectoryFile, RoundTripsThePaperTrajectory) {
  const Trajectory in = PaperTrajectory();
  const json j = ToJson(in);
  EXPECT_EQ(j["schema"], "pneumo.trajectory/1");
  const Trajectory out = TrajectoryFromJson(json::parse(j.dump()), "paper.json");
  EXPECT_TRUE(SameBits(out.initial_position_m(), in.initial_position_m()));
  ASSERT_EQ(out.segments().size(), in.segments().size());
  for (std::size_t i = 0; i < in.segments().size(); ++i) {
    EXPECT_EQ(out.segments()[i].kind, in.segments()[i].kind);
    EXPECT_TRUE(SameBits(out.segments()[i].duration_s, in.segments()[i].duration_s));
    if (in.segments()[i].kind == Segment::Kind::kMove) {
      EXPECT_TRUE(SameBits(out.segments()[i].to_m, in.segments()[i].to_m));
    }
  }
  EXPECT_EQ(ToJson(out), j);
}

TEST(TrajectoryFile, WritesTheDocumentedLayout) {
  EXPECT_EQ(ToJson(TrajectoryFromJson(ExampleTrajectory(), "t.json")), ExampleTrajectory());
}

TEST(TrajectoryFile, ReportsTheSegmentsPath) {
  json j = ExampleTrajectory();
  j["segments"][3].erase("duration_s");
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/3/duration_s: missing required number"));
  j = ExampleTrajectory();
  j["segments"][2]["hold_s"] = -1.0;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/2/hold_s: must be > 0"));
  j = ExampleTrajectory();
  j["segments"][1]["move_to_m"] = "up";
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("/segments/1/move_to_m: expected a number"));
}

TEST(TrajectoryFile, RejectsSegmentsThatAreNeitherHoldNorMove) {
  json j = ExampleTrajectory();
  j["segments"][4] = {{"hold_s", 1.0}, {"move_to_m", 0.0}};
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); }, Throws("t.json: /segments/4: expected"));
  j["segments"][4] = json::object();
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); }, Throws("t.json: /segments/4: expected"));
  j["segments"][4] = 1.0;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/4: expected an object"));
}

TEST(TrajectoryFile, RejectsMissingOrEmptySegments) {
  json j = ExampleTrajectory();
  j["segments"] = json::array();
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); }, Throws("t.json: /segments", "non-empty"));
  j.erase("segments");
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); }, Throws("t.json: /segments: missing"));
  j = ExampleTrajectory();
  j.erase("initial_position_m");
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); }, Throws("/initial_position_m: missing"));
}

// A 1e300 s hold is a sample count no integer holds (a double -> size_t cast that UBSan's
// float-cast-overflow reports in every simulation), a 5e-324 s move an infinite reference.
TEST(TrajectoryFile, RejectsDurationsAndPositionsNoSimulationCanCount) {
  json j = ExampleTrajectory();
  j["segments"][0]["hold_s"] = 1e300;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/0/hold_s: must be in [0.001, 3600], found 1e+300 (a segment lasts 1 ms to an hour)"));
  j = ExampleTrajectory();
  j["segments"][1]["duration_s"] = 5e-324;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/1/duration_s: must be in [0.001, 3600], found 5e-324"));
  j = ExampleTrajectory();
  j["segments"] = json::array();
  for (int i = 0; i < 25; ++i) j["segments"].push_back({{"hold_s", 3600.0}});
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/1: the trajectory lasts 7200 s up to here, more than an hour"));
  j = ExampleTrajectory();
  j["segments"][1]["move_to_m"] = 1e308;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /segments/1/move_to_m: must be in [-5, 5], found 1e+308"));
  j = ExampleTrajectory();
  j["initial_position_m"] = -1e308;
  EXPECT_THAT([&] { TrajectoryFromJson(j, "t.json"); },
              Throws("t.json: /initial_position_m: must be in [-5, 5], found -1e+308"));
}

// ----- files

TEST_F(JsonFiles, ModelFileRoundTripsBitwise) {
  const Model in = AwkwardModel();
  const std::string path = PathOf("model.json");
  WriteModel(path, in);
  ExpectSameModel(in, ReadModel(path));
}

TEST_F(JsonFiles, EveryWriterHasAReader) {
  WriteBox(PathOf("box.json"), UncertaintyBox{});
  EXPECT_EQ(ReadBox(PathOf("box.json")).phi_rel, UncertaintyBox{}.phi_rel);
  Gains g = GainsFromJson(ExampleGains(), "example");
  WriteGains(PathOf("gains.json"), g);
  EXPECT_EQ(ReadGains(PathOf("gains.json")).controller.alpha_M, 7000.0);
  WriteTrajectory(PathOf("t.json"), PaperTrajectory());
  EXPECT_EQ(ReadTrajectory(PathOf("t.json")).segments().size(),
            PaperTrajectory().segments().size());
  WriteJsonFile(PathOf("any.json"), json{{"a", 1}});
  EXPECT_EQ(ReadJsonFile(PathOf("any.json")), (json{{"a", 1}}));
}

TEST_F(JsonFiles, ReadersNameTheFileInErrors) {
  json j = ExampleModel();
  j["geometry"].erase("stroke_m");
  const std::string path = Write("model.json", j.dump());
  EXPECT_THAT([&] { ReadModel(path); }, Throws(path + ": /geometry/stroke_m: missing"));
}

TEST_F(JsonFiles, ReportsSyntaxErrorsWithTheirLine) {
  const std::string path =
      Write("bad.json", "{\n  \"schema\": \"pneumo.box/1\",\n  \"phi_rel\": ,\n}\n");
  EXPECT_THAT([&] { ReadJsonFile(path); }, Throws(path + ":3: invalid JSON", "line 3"));
}

TEST_F(JsonFiles, RejectsAnEmptyFile) {
  const std::string path = Write("empty.json", "  \n");
  EXPECT_THAT([&] { ReadJsonFile(path); }, Throws(path, "empty file"));
}

TEST_F(JsonFiles, RejectsATruncatedFile) {
  const std::string path = Write("cut.json", ToJson(UncertaintyBox{}).dump(2).substr(0, 40));
  EXPECT_THAT([&] { ReadBox(path); }, Throws(path, "invalid JSON"));
}

TEST_F(JsonFiles, RefusesAKeyGivenTwiceNamingIt) {
  // The last would silently win: a typo-free file cannot mean both.
  const std::string path = Write("gains.json", R"({"schema": "pneumo.gains/1",
      "controller": {"law": "twisting", "alpha_m": -1, "alpha_m": 20}})");
  EXPECT_THAT([&] { ReadJsonFile(path); }, Throws(path + ": /controller/alpha_m", "appears twice"));
  // The same key in two objects is fine.
  EXPECT_NO_THROW(ReadJsonFile(Write("ok.json", R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})")));
}

TEST_F(JsonFiles, RefusesNestingDeeperThanAnyPneumoFileWithoutCrashing) {
  // 200 000 levels: the parse stops at kMaxJsonDepth, long before the stack could overflow.
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const std::string path = Write("deep.json", R"({"fit": )" + deep + "}");
  EXPECT_THAT([&] { ReadJsonFile(path); }, Throws(path, "nested deeper than 64 levels"));
  // kMaxJsonDepth - 1 levels of arrays inside the top object still parse.
  const std::string ok = std::string(kMaxJsonDepth - 1, '[') + std::string(kMaxJsonDepth - 1, ']');
  EXPECT_NO_THROW(ReadJsonFile(Write("ok.json", R"({"fit": )" + ok + "}")));
}

// Found by fuzz/json_readers_fuzz (corpus: huge_numbers.json): nlohmann's out_of_range escaped.
TEST(JsonText, RefusesANumberBeyondADoubleWithAFormatError) {
  EXPECT_THAT([] { ParseJson(R"({"schema": "pneumo.box/1", "phi_rel": 1e999})", "big.json"); },
              Throws("big.json:1: the number 1e999 is out of the range of a double"));
  EXPECT_THAT([] { ParseJson("-1e400", "neg.json"); }, Throws("neg.json:1: the number -1e400", "out of the range of a double"));
}

TEST_F(JsonFiles, NamesAnUnreadablePath) {
  const std::string path = PathOf("absent.json");
  EXPECT_THAT([&] { ReadJsonFile(path); }, ThrowsMessage<std::runtime_error>(HasSubstr(path)));
}

}  // namespace
}  // namespace pneumo::model

// `pneumo.rig/1` parameters: defaults, round trip, and errors that name the JSON path.
#include "pneumo/rig/rig_params.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "pneumo/model/errors.hpp"

namespace pneumo::rig {
namespace {

using nlohmann::json;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const json& j) {
  try {
    RigParamsFromJson(j, "rig.json");
  } catch (const model::FormatError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RigParams, DefaultsArePhysicsSection10) {
  const RigParams p = DefaultRigParams();
  EXPECT_EQ(p.geometry.area_P_m2, 8.0425e-4);
  EXPECT_EQ(p.geometry.area_N_m2, 4.9009e-4);
  EXPECT_EQ(p.geometry.dead_volume_P_m3, 1.0e-5);
  EXPECT_EQ(p.geometry.stroke_m, 0.5);
  EXPECT_EQ(p.gas.polytropic_k, 1.2);
  EXPECT_EQ(p.supply_pressure_Pa, 7.0e5);
  EXPECT_EQ(p.exhaust_pressure_Pa, 1.0e5);
  EXPECT_EQ(p.friction.viscous_N_s_per_m, 50.0);
  EXPECT_EQ(p.friction.coulomb_N, 20.0);
  EXPECT_EQ(p.friction.static_N, 30.0);
  EXPECT_EQ(p.friction.stribeck_velocity_m_s, 0.02);
  EXPECT_EQ(p.valve_P.sonic_conductance_max_m3_per_s_Pa, 1.0e-8);
  EXPECT_EQ(p.valve_P.leakage_fraction, 0.015);
  EXPECT_EQ(p.mass_kg, 27.0);
  EXPECT_NEAR(p.external_force_N(), 31.416, 1e-9);  // 1e5 * (S_P - S_N)
}

TEST(RigParams, SchemaAloneGivesTheDefaults) {
  const RigParams p = RigParamsFromJson(json{{"schema", "pneumo.rig/1"}}, "rig.json");
  EXPECT_EQ(ToJson(p), ToJson(DefaultRigParams()));
}

TEST(RigParams, RoundTripsThroughJson) {
  RigParams p = DefaultRigParams();
  p.mass_kg = 47.0;
  p.valve_N.critical_ratio = 0.28;
  p.sensors.adc_bits = 12;
  p.friction.static_N = 35.0;
  const RigParams q = RigParamsFromJson(ToJson(p), "rig.json");
  EXPECT_EQ(ToJson(q), ToJson(p));
  EXPECT_EQ(q.mass_kg, 47.0);
  EXPECT_EQ(q.valve_N.critical_ratio, 0.28);
  EXPECT_EQ(q.sensors.adc_bits, 12);
}

TEST(RigParams, PartialObjectsKeepTheOtherDefaults) {
  const RigParams p = RigParamsFromJson(
      json{{"schema", "pneumo.rig/1"}, {"valve_N", {{"spool_time_constant_s", 0.003}}}},
      "rig.json");
  EXPECT_EQ(p.valve_N.spool_time_constant_s, 0.003);
  EXPECT_EQ(p.valve_N.critical_ratio, 0.32);
  EXPECT_EQ(p.valve_N.sonic_conductance_max_m3_per_s_Pa, 0.96e-8);
}

TEST(RigParams, UnknownKeyIsAnErrorNamingItsPath) {
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"valve_P", {{"critcal_ratio", 0.3}}}}),
              AllOf(HasSubstr("rig.json: /valve_P/critcal_ratio: unknown key"),
                    HasSubstr("critical_ratio")));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"mass", 30}}),
              HasSubstr("rig.json: /mass: unknown key"));
}

// Values a rig cannot mean (model/limits.hpp): a file may spell them, the rig may not run them
// (a sample time of 1e-9 s never ends, 1e300 kg overflows).
TEST(RigParams, AbsurdValuesAreErrorsNamingTheirRange) {
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"mass_kg", 1e300}}),
              HasSubstr("rig.json: /mass_kg: expected a number in (0, 10000] (kg), got 1e+300"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"sample_time_s", 1e-9}}),
              HasSubstr("rig.json: /sample_time_s: expected a number in [0.0001, 1] (s)"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"gas", {{"polytropic_k", 40.0}}}}),
              HasSubstr("rig.json: /gas/polytropic_k: expected a number in [1, 1.67]"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"supply_pressure_Pa", 1e308}}),
              HasSubstr("rig.json: /supply_pressure_Pa: expected a number in (0, 1e7]"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"valve_P", {{"spool_time_constant_s", 1e300}}}}),
              HasSubstr("rig.json: /valve_P/spool_time_constant_s: expected a number in (0, 1] (s)"));
}

TEST(RigParams, InvalidValueIsAnErrorNamingItsPath) {
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"mass_kg", "heavy"}}),
              HasSubstr("rig.json: /mass_kg: expected a number in (0, 10000] (kg)"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"mass_kg", -3}}),
              HasSubstr("rig.json: /mass_kg: expected a number in (0, 10000] (kg), got -3"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"valve_N", {{"critical_ratio", 1.2}}}}),
              HasSubstr("rig.json: /valve_N/critical_ratio: expected a number in (0, 1)"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"friction", {{"static_N", 10.0}}}}),
              HasSubstr("rig.json: /friction/static_N: expected a number >= coulomb_N"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"sensors", {{"adc_bits", 16.5}}}}),
              HasSubstr("rig.json: /sensors/adc_bits: expected an integer in [1, 32]"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"gas", 3}}),
              HasSubstr("rig.json: /gas: expected a JSON object"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.rig/1"}, {"supply_pressure_Pa", 0.5e5}}),
              HasSubstr("rig.json: /supply_pressure_Pa: expected a number > exhaust_pressure_Pa"));
}

TEST(RigParams, SchemaIsRequired) {
  EXPECT_THAT(ErrorOf(json::object()), HasSubstr("rig.json: /schema: missing"));
  EXPECT_THAT(ErrorOf({{"schema", "pneumo.model/1"}}),
              HasSubstr("rig.json: /schema: expected \"pneumo.rig/1\""));
  EXPECT_THAT(ErrorOf(json::array()), HasSubstr("rig.json: /: expected a JSON object"));
}

TEST(RigParams, ShippedDefaultFileHoldsTheDefaults) {
  const RigParams p = ReadRigParams(std::string(PNEUMO_SOURCE_DIR) + "/data/rig_default.json");
  EXPECT_EQ(ToJson(p), ToJson(DefaultRigParams()));
}

}  // namespace
}  // namespace pneumo::rig

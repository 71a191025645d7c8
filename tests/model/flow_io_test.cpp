#include "pneumo/model/flow_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pneumo/model/errors.hpp"

namespace pneumo::model {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::ThrowsMessage;

auto Throws(const std::string& a, const std::string& b = "") {
  return ThrowsMessage<FormatError>(::testing::AllOf(HasSubstr(a), HasSubstr(b)));
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

// The example of formats.md; the header is line 5.
const std::string kExample =
    "# pneumo.flow/1\n"
    "# supply_pressure_Pa: 700000\n"
    "# exhaust_pressure_Pa: 100000\n"
    "# temperature_K: 293.15\n"
    "u[V],p[Pa],qm[kg/s]\n"
    "2.0,300000,0.00412\n"
    "-2.0,300000,-0.0031\n";

TEST(FlowReader, ReadsTheFormatsMdExample) {
  const FlowMeasurements flow = ParseFlow(kExample, "bench.csv");
  ASSERT_EQ(flow.size(), 2u);
  EXPECT_EQ(flow.supply_pressure_Pa, 700000.0);
  EXPECT_EQ(flow.exhaust_pressure_Pa, 100000.0);
  EXPECT_EQ(flow.temperature_K, 293.15);
  EXPECT_THAT(flow.u_V, ElementsAre(2.0, -2.0));
  EXPECT_THAT(flow.p_Pa, ElementsAre(300000.0, 300000.0));
  EXPECT_THAT(flow.qm_kg_per_s, ElementsAre(0.00412, -0.0031));
}

TEST(FlowReader, ConvertsUnitsToSi) {
  const FlowMeasurements flow =
      ParseFlow("# pneumo.flow/1\nqm[g/s],p[bar],u[V]\n4.12,3,2\n-1.5,250e-3,1\n", "units.csv");
  EXPECT_DOUBLE_EQ(flow.qm_kg_per_s[0], 0.00412);
  EXPECT_DOUBLE_EQ(flow.qm_kg_per_s[1], -0.0015);
  EXPECT_DOUBLE_EQ(flow.p_Pa[0], 300000.0);
  EXPECT_DOUBLE_EQ(flow.p_Pa[1], 25000.0);
  EXPECT_THAT(flow.u_V, ElementsAre(2.0, 1.0));
  const FlowMeasurements kpa =
      ParseFlow("# pneumo.flow/1\nu[V],p[kPa],qm[kg/s]\n0,350,0\n", "kpa.csv");
  EXPECT_DOUBLE_EQ(kpa.p_Pa[0], 350000.0);
}

TEST(FlowReader, KeepsUnknownMetadataAndIgnoresExtraColumns) {
  const FlowMeasurements flow =
      ParseFlow("# pneumo.flow/1\n# valve: MPYE-5\nu[V],p[Pa],qm[kg/s],T_gas[K]\n1,2e5,0.001,295\n",
                "extra.csv");
  EXPECT_THAT(flow.metadata, ElementsAre(Pair("valve", "MPYE-5")));
  EXPECT_FALSE(flow.supply_pressure_Pa.has_value());
  EXPECT_EQ(flow.size(), 1u);
}

TEST(FlowReader, DoesNotRequireTimeToIncrease) {
  const FlowMeasurements flow =
      ParseFlow("# pneumo.flow/1\nu[V],p[Pa],qm[kg/s]\n1,2e5,0.001\n1,2e5,0.001\n", "rep.csv");
  EXPECT_EQ(flow.size(), 2u);
}

TEST(FlowReader, RejectsAnotherSchema) {
  EXPECT_THAT([] { ParseFlow("# pneumo.log/1\nu[V],p[Pa],qm[kg/s]\n1,1,1\n", "f.csv"); },
              Throws("f.csv:1: expected '# pneumo.flow/1'"));
}

TEST(FlowReader, RejectsMissingColumn) {
  EXPECT_THAT([] { ParseFlow("# pneumo.flow/1\nu[V],p[Pa]\n1,1\n", "f.csv"); },
              Throws("f.csv:2: column 'qm'", "missing"));
}

TEST(FlowReader, RejectsUnknownUnit) {
  EXPECT_THAT([] { ParseFlow("# pneumo.flow/1\nu[V],p[Pa],qm[l/min]\n1,1,1\n", "f.csv"); },
              Throws("f.csv:2: column 'qm'", "unknown unit 'l/min'"));
}

TEST(FlowReader, RejectsNonPositivePressure) {
  EXPECT_THAT([] { ParseFlow(kExample + "1,-3,0\n", "f.csv"); },
              Throws("f.csv:8: column 'p'", "> 0"));
}

TEST(FlowReader, RejectsNaNAndNonNumbers) {
  EXPECT_THAT([] { ParseFlow(kExample + "1,2e5,NaN\n", "f.csv"); },
              Throws("f.csv:8: column 'qm'", "finite"));
  EXPECT_THAT([] { ParseFlow(kExample + "one,2e5,0\n", "f.csv"); },
              Throws("f.csv:8: column 'u'", "expected a number"));
}

TEST(FlowReader, RejectsHeaderOnlyFile) {
  EXPECT_THAT([] { ParseFlow("# pneumo.flow/1\nu[V],p[Pa],qm[kg/s]\n", "f.csv"); },
              Throws("f.csv:2:", "no data rows"));
}

TEST(FlowReader, RejectsNonNumericKnownMetadata) {
  EXPECT_THAT(
      [] {
        ParseFlow("# pneumo.flow/1\n# temperature_K: warm\nu[V],p[Pa],qm[kg/s]\n1,1,1\n", "f.csv");
      },
      Throws("f.csv:2:", "'temperature_K'"));
}

TEST(FlowWriter, RoundTripsBitwise) {
  FlowMeasurements in;
  in.supply_pressure_Pa = 7e5 / 3.0;
  in.temperature_K = 293.15;
  in.metadata = {{"valve", "MPYE-5"}, {"temperature_K", "0"}};
  for (int i = 0; i < 50; ++i) {
    in.u_V.push_back(-10.0 + 0.4 * i / 3.0);
    in.p_Pa.push_back(1e5 + 12345.678 * i);
    in.qm_kg_per_s.push_back(1e-3 * std::sin(i));
  }
  const std::string text = FormatFlow(in);
  EXPECT_TRUE(text.starts_with(
      "# pneumo.flow/1\n# supply_pressure_Pa: 233333.33333333334\n# temperature_K: 293.15\n"
      "# valve: MPYE-5\nu[V],p[Pa],qm[kg/s]\n"));
  const FlowMeasurements out = ParseFlow(text, "round.csv");
  EXPECT_TRUE(SameBits(in.u_V, out.u_V));
  EXPECT_TRUE(SameBits(in.p_Pa, out.p_Pa));
  EXPECT_TRUE(SameBits(in.qm_kg_per_s, out.qm_kg_per_s));
  EXPECT_EQ(out.supply_pressure_Pa, in.supply_pressure_Pa);
  EXPECT_FALSE(out.exhaust_pressure_Pa.has_value());
  EXPECT_EQ(out.temperature_K, in.temperature_K);
}

TEST(FlowWriter, WriteFlowThenReadFlowFromDisk) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pneumo_flow_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "flow.csv").string();
  FlowMeasurements in = ParseFlow(kExample, "example");
  WriteFlow(path, in);
  const FlowMeasurements out = ReadFlow(path);
  EXPECT_TRUE(SameBits(in.qm_kg_per_s, out.qm_kg_per_s));
  EXPECT_EQ(out.metadata, in.metadata);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pneumo::model

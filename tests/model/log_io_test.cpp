#include "pneumo/model/log_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pneumo/model/errors.hpp"

namespace pneumo::model {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::ThrowsMessage;

// A fresh directory per test, removed afterwards.
class LogFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pneumo_log_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string PathOf(const std::string& file) const { return (dir_ / file).string(); }

  std::filesystem::path dir_;
};

// The example of formats.md: the header is line 8, data rows start on line 9.
const std::string kHead =
    "# pneumo.log/1\n"
    "# rig: LAI bench, 32/20 mm cylinder\n"
    "# mass_kg: 27\n"
    "# supply_pressure_Pa: 700000\n"
    "# exhaust_pressure_Pa: 100000\n"
    "# temperature_K: 293.15\n"
    "# sample_time_s: 0.004\n"
    "t[s],u[V],p_P[Pa],p_N[Pa],y[m],v[m/s],y_ref[m]\n";

std::string WithRows(const std::vector<std::string>& rows) {
  std::string text = kHead;
  for (const auto& r : rows) text += r + "\n";
  return text;
}

const std::vector<std::string> kGoodRows = {
    "0.000,0.000,401234.5,399876.1,-0.12500,0.0000,-0.12500",
    "0.004,1.5,402000,399000,-0.12499,0.001,-0.12500",
    "0.008,2.5,403000,398000,-0.12490,0.002,-0.12495",
};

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

TEST(LogReader, ReadsTheFormatsMdExample) {
  const RigLog log = ParseLog(WithRows(kGoodRows), "run.csv");
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.rig, "LAI bench, 32/20 mm cylinder");
  EXPECT_EQ(log.mass_kg, 27.0);
  EXPECT_EQ(log.supply_pressure_Pa, 700000.0);
  EXPECT_EQ(log.exhaust_pressure_Pa, 100000.0);
  EXPECT_EQ(log.temperature_K, 293.15);
  EXPECT_EQ(log.sample_time_s, 0.004);
  EXPECT_THAT(log.t_s, ElementsAre(0.0, 0.004, 0.008));
  EXPECT_THAT(log.u_V, ElementsAre(0.0, 1.5, 2.5));
  EXPECT_THAT(log.p_P_Pa, ElementsAre(401234.5, 402000.0, 403000.0));
  EXPECT_THAT(log.p_N_Pa, ElementsAre(399876.1, 399000.0, 398000.0));
  EXPECT_THAT(log.y_m, ElementsAre(-0.125, -0.12499, -0.1249));
  EXPECT_THAT(log.v_m_s, ElementsAre(0.0, 0.001, 0.002));
  EXPECT_THAT(log.y_ref_m, ElementsAre(-0.125, -0.125, -0.12495));
  EXPECT_TRUE(log.a_m_s2.empty());
  EXPECT_EQ(log.metadata.size(), 6u);
}

TEST(LogReader, ConvertsUnitsToSi) {
  const std::string text =
      "# pneumo.log/1\n"
      "t[ms],u[V],p_P[kPa],p_N[bar],y[mm],v[mm/s],a[mm/s^2],y_ref[mm]\n"
      "4,1,400,3.5,12.5,250,-1500,10\n"
      "8,2,0.5,1,-125,0,0,0\n";
  const RigLog log = ParseLog(text, "units.csv");
  ASSERT_EQ(log.size(), 2u);
  EXPECT_DOUBLE_EQ(log.t_s[0], 0.004);
  EXPECT_DOUBLE_EQ(log.t_s[1], 0.008);
  EXPECT_DOUBLE_EQ(log.p_P_Pa[0], 400000.0);
  EXPECT_DOUBLE_EQ(log.p_P_Pa[1], 500.0);
  EXPECT_DOUBLE_EQ(log.p_N_Pa[0], 350000.0);
  EXPECT_DOUBLE_EQ(log.p_N_Pa[1], 100000.0);
  EXPECT_DOUBLE_EQ(log.y_m[0], 0.0125);
  EXPECT_DOUBLE_EQ(log.y_m[1], -0.125);
  EXPECT_DOUBLE_EQ(log.v_m_s[0], 0.25);
  EXPECT_DOUBLE_EQ(log.a_m_s2[0], -1.5);
  EXPECT_DOUBLE_EQ(log.y_ref_m[0], 0.01);
}

TEST(LogReader, ConvertsMegapascal) {
  const RigLog log =
      ParseLog("# pneumo.log/1\nt[s],u[V],p_P[MPa],p_N[Pa],y[m]\n0,0,0.7,1e5,0\n", "mpa.csv");
  EXPECT_DOUBLE_EQ(log.p_P_Pa[0], 700000.0);
}

TEST(LogReader, AcceptsAnyColumnOrderAndIgnoresExtraColumns) {
  const std::string text =
      "# pneumo.log/1\n"
      "y[m],valve_temp[degC],p_N[Pa],t[s],note[],u[V],p_P[Pa]\n"
      "0.1,35.2,200000,0.5,hello,-1,300000\n";
  const RigLog log = ParseLog(text, "order.csv");
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log.y_m[0], 0.1);
  EXPECT_EQ(log.p_N_Pa[0], 200000.0);
  EXPECT_EQ(log.t_s[0], 0.5);
  EXPECT_EQ(log.u_V[0], -1.0);
  EXPECT_EQ(log.p_P_Pa[0], 300000.0);
  EXPECT_TRUE(log.v_m_s.empty());
  EXPECT_TRUE(log.y_ref_m.empty());
}

TEST(LogReader, KeepsUnknownMetadataKeysInFileOrder) {
  const std::string text =
      "# pneumo.log/1\n"
      "# operator: J. Doe\n"
      "# mass_kg: 12.5\n"
      "# note: valve: new, seal: old\n"
      "t[s],u[V],p_P[Pa],p_N[Pa],y[m]\n"
      "0,0,1e5,1e5,0\n";
  const RigLog log = ParseLog(text, "meta.csv");
  EXPECT_THAT(log.metadata,
              ElementsAre(Pair("operator", "J. Doe"),
                          Pair("mass_kg", "12.5"),
                          Pair("note", "valve: new, seal: old")));
  EXPECT_EQ(log.mass_kg, 12.5);
  EXPECT_FALSE(log.rig.has_value());
  EXPECT_FALSE(log.sample_time_s.has_value());
}

TEST(LogReader, AcceptsCrlfAndTrailingBlankLines) {
  std::string text;
  for (char c : WithRows(kGoodRows)) {
    if (c == '\n') text += '\r';
    text += c;
  }
  text += "\r\n\r\n\n";
  const RigLog log = ParseLog(text, "crlf.csv");
  EXPECT_EQ(log.size(), 3u);
  EXPECT_EQ(log.rig, "LAI bench, 32/20 mm cylinder");
  EXPECT_EQ(log.y_ref_m.back(), -0.12495);
}

// Found by fuzz/log_reader_fuzz (corpus: crash_lone_cr_in_metadata.csv): a metadata key with a
// lone CR was read, and the writer then refused to write the log back.
TEST(LogReader, RejectsALoneCarriageReturnInsideALine) {
  EXPECT_THAT(
      [] {
        ParseLog("# pneumo.log/1\n# supply_\rpressure_Pa: 7e5\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n",
                 "cr.csv");
      },
      Throws("cr.csv:2: a carriage return inside the line"));
  EXPECT_THAT([] { ParseLog("# pneumo.log/1\r\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\r\n0,0\r,1,1,0\r\n", "cr.csv"); },
              Throws("cr.csv:3: a carriage return"));
}

TEST(LogReader, RejectsMissingSchemaLine) {
  EXPECT_THAT([] { ParseLog("t[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n", "a.csv"); },
              Throws("a.csv:1: expected '# pneumo.log/1'"));
  EXPECT_THAT([] { ParseLog("# pneumo.flow/1\nu[V],p[Pa],qm[kg/s]\n0,1,0\n", "a.csv"); },
              Throws("a.csv:1: expected '# pneumo.log/1'", "pneumo.flow/1"));
}

TEST(LogReader, RejectsEmptyFile) {
  EXPECT_THAT([] { ParseLog("", "empty.csv"); }, Throws("empty.csv:1:", "empty file"));
}

TEST(LogReader, RejectsHeaderOnlyFile) {
  EXPECT_THAT([] { ParseLog(kHead, "head.csv"); }, Throws("head.csv:8:", "no data rows"));
  EXPECT_THAT([] { ParseLog(kHead + "\n\n", "head.csv"); }, Throws("head.csv:8:", "no data rows"));
}

TEST(LogReader, RejectsFileWithoutHeader) {
  EXPECT_THAT([] { ParseLog("# pneumo.log/1\n# mass_kg: 3\n", "nohead.csv"); },
              Throws("nohead.csv", "no header line"));
}

TEST(LogReader, RejectsMissingColumn) {
  EXPECT_THAT([] { ParseLog("# pneumo.log/1\nt[s],u[V],p_P[Pa],y[m]\n0,0,1,0\n", "m.csv"); },
              Throws("m.csv:2: column 'p_N'", "missing required column"));
}

TEST(LogReader, RejectsUnknownUnit) {
  EXPECT_THAT(
      [] { ParseLog("# pneumo.log/1\nt[s],u[V],p_P[psi],p_N[Pa],y[m]\n0,0,1,1,0\n", "u.csv"); },
      Throws("u.csv:2: column 'p_P'", "unknown unit 'psi'"));
  EXPECT_THAT(
      [] { ParseLog("# pneumo.log/1\nt[min],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n", "u.csv"); },
      Throws("column 't'", "'min'"));
}

TEST(LogReader, RejectsColumnWithoutUnit) {
  EXPECT_THAT(
      [] { ParseLog("# pneumo.log/1\nt,u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n", "nounit.csv"); },
      Throws("nounit.csv:2: column 't'", "name[unit]"));
}

TEST(LogReader, RejectsDuplicateColumn) {
  EXPECT_THAT(
      [] {
        ParseLog("# pneumo.log/1\nt[s],u[V],p_P[Pa],p_N[Pa],y[m],u[V]\n0,0,1,1,0,0\n", "dup.csv");
      },
      Throws("dup.csv:2: column 'u'", "duplicate"));
}

TEST(LogReader, RejectsNaN) {
  auto rows = kGoodRows;
  rows.push_back("0.012,nan,403000,398000,-0.12490,0.002,-0.12495");
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "nan.csv"); },
              Throws("nan.csv:12: column 'u'", "finite"));
}

TEST(LogReader, RejectsInfinity) {
  auto rows = kGoodRows;
  rows[1] = "0.004,1.5,inf,399000,-0.12499,0.001,-0.12500";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "inf.csv"); },
              Throws("inf.csv:10: column 'p_P'", "finite"));
  rows[1] = "0.004,1.5,402000,399000,-0.12499,1e999,-0.12500";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "inf.csv"); },
              Throws("inf.csv:10: column 'v'", "finite"));
}

// Found by fuzz/log_reader_fuzz (corpus: huge_numbers.csv): finite as written, +inf in SI.
TEST(LogReader, RejectsAValueThatIsInfiniteOnlyAfterUnitConversion) {
  EXPECT_THAT(
      [] { ParseLog("# pneumo.log/1\nt[s],u[V],p_P[kPa],p_N[Pa],y[m]\n0,0,1e306,4e5,0\n", "k.csv"); },
      Throws("k.csv:3: column 'p_P': expected a finite number, found '1e306' kPa, not finite in Pa"));
  EXPECT_THAT(
      [] { ParseLog("# pneumo.log/1\nt[s],u[V],p_P[Pa],p_N[MPa],y[m]\n0,0,4e5,1.8e303,0\n", "m.csv"); },
      Throws("m.csv:3: column 'p_N'", "not finite in Pa"));
}

TEST(LogReader, RejectsNonNumber) {
  auto rows = kGoodRows;
  rows[2] = "0.008,2.5,403000,398000,-0.1249x,0.002,-0.12495";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "x.csv"); },
              Throws("x.csv:11: column 'y'", "expected a number, found '-0.1249x'"));
  rows[2] = "0.008,2.5,403000,,-0.1249,0.002,-0.12495";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "x.csv"); },
              Throws("x.csv:11: column 'p_N'", "expected a number"));
}

TEST(LogReader, RejectsTimeGoingBackwards) {
  auto rows = kGoodRows;
  rows.push_back("0.006,2.5,403000,398000,-0.12490,0.002,-0.12495");
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "back.csv"); },
              Throws("back.csv:12: column 't'", "strictly increase"));
}

TEST(LogReader, RejectsRepeatedTime) {
  auto rows = kGoodRows;
  rows.push_back("0.008,2.5,403000,398000,-0.12490,0.002,-0.12495");
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "same.csv"); },
              Throws("same.csv:12: column 't'", "line 11"));
}

// formats.md: the nominal step is sample_time_s (0.004 s in kHead). Milliseconds under t[s]
// make the rows 4 s apart, 1000 x the sample time: refused on the header's line (8).
TEST(LogReader, RejectsAMedianStepMoreThanTwiceTheSampleTime) {
  const std::vector<std::string> rows = {
      "0,0.000,401234.5,399876.1,-0.12500,0.0000,-0.12500",
      "4,1.5,402000,399000,-0.12499,0.001,-0.12500",
      "8,2.5,403000,398000,-0.12490,0.002,-0.12495",
  };
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "ms.csv"); },
              Throws("ms.csv:8: column 't': the median step between rows is 4 s (t in s), but "
                     "sample_time_s is 0.004 s: more than a factor of 2 longer",
                     "is the t column's unit right?"));
}

// Seconds under t[ms]: rows 4 us apart, 1/1000 of the sample time.
TEST(LogReader, RejectsAMedianStepLessThanHalfTheSampleTime) {
  std::string text = kHead;
  text.replace(text.find("t[s]"), 4, "t[ms]");
  for (const auto& r : kGoodRows) text += r + "\n";
  EXPECT_THAT([&] { ParseLog(text, "tms.csv"); },
              Throws("tms.csv:8: column 't': the median step between rows is 4",
                     "s (t in ms), but sample_time_s is 0.004 s: more than a factor of 2 shorter; is "
                     "the t column's unit right?"));
}

// Uneven rows pass as long as the median step is within a factor of 2 of sample_time_s: a
// dropped sample (a 12 ms gap among 4 ms steps), and steps of exactly 2 x 4 ms (the bound).
TEST(LogReader, AcceptsUnevenRowsAndAMedianStepOfTwiceTheSampleTime) {
  const std::string tail = ",1.5,402000,399000,-0.12499,0.001,-0.12500";
  const auto log = [&](const std::vector<std::string>& times) {
    std::vector<std::string> rows;
    for (const auto& t : times) rows.push_back(t + tail);
    return WithRows(rows);
  };
  EXPECT_EQ(ParseLog(log({"0", "0.004", "0.008", "0.020", "0.024"}), "gap.csv").size(), 5u);
  EXPECT_EQ(ParseLog(log({"0", "0.008", "0.016"}), "twice.csv").size(), 3u);
  EXPECT_THAT([&] { ParseLog(log({"0", "0.009", "0.018"}), "more.csv"); }, Throws("more.csv:8: column 't'"));
  // 2 ms steps: half the sample time, the other bound.
  EXPECT_EQ(ParseLog(log({"0", "0.002", "0.004"}), "half.csv").size(), 3u);
  EXPECT_THAT([&] { ParseLog(log({"0", "0.0019", "0.0038"}), "less.csv"); }, Throws("less.csv:8: column 't'"));
}

// Without sample_time_s there is no nominal step to compare with.
TEST(LogReader, DoesNotCheckTheStepOfALogWithoutSampleTime) {
  const std::string text =
      "# pneumo.log/1\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,4e5,4e5,0\n4,0,4e5,4e5,0\n8,0,4e5,4e5,0\n";
  EXPECT_EQ(ParseLog(text, "no_ts.csv").size(), 3u);
}

TEST(LogReader, RejectsNonPositivePressure) {
  auto rows = kGoodRows;
  rows[0] = "0.000,0.000,0,399876.1,-0.12500,0.0000,-0.12500";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "p.csv"); }, Throws("p.csv:9: column 'p_P'", "> 0"));
  rows[0] = "0.000,0.000,401234.5,-2,-0.12500,0.0000,-0.12500";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "p.csv"); }, Throws("p.csv:9: column 'p_N'", "> 0"));
}

TEST(LogReader, RejectsWrongFieldCount) {
  auto rows = kGoodRows;
  rows[1] = "0.004,1.5,402000,399000,-0.12499,0.001";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "n.csv"); },
              Throws("n.csv:10:", "expected 7 fields as in the header, found 6"));
  rows[1] = "0.004,1.5,402000,399000,-0.12499,0.001,0,0";
  EXPECT_THAT([&] { ParseLog(WithRows(rows), "n.csv"); }, Throws("n.csv:10:", "found 8"));
}

TEST(LogReader, RejectsBlankLineInsideData) {
  const std::string text = kHead + kGoodRows[0] + "\n\n" + kGoodRows[1] + "\n";
  EXPECT_THAT([&] { ParseLog(text, "blank.csv"); }, Throws("blank.csv:10:", "blank line"));
}

TEST(LogReader, RejectsKnownMetadataThatIsNotANumber) {
  const std::string text =
      "# pneumo.log/1\n# sample_time_s: 4 ms\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n";
  EXPECT_THAT([&] { ParseLog(text, "meta.csv"); }, Throws("meta.csv:2:", "'sample_time_s'"));
  const std::string nan_mass =
      "# pneumo.log/1\n# mass_kg: nan\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n";
  EXPECT_THAT([&] { ParseLog(nan_mass, "meta.csv"); }, Throws("meta.csv:2:", "'mass_kg'"));
}

TEST(LogReader, RejectsKnownMetadataGivenTwice) {
  const std::string text =
      "# pneumo.log/1\n# mass_kg: 3\n# mass_kg: 4\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n";
  EXPECT_THAT([&] { ParseLog(text, "twice.csv"); }, Throws("twice.csv:3:", "'mass_kg'"));
}

TEST(LogReader, RejectsMalformedMetadataLine) {
  const std::string text =
      "# pneumo.log/1\n# just a comment\nt[s],u[V],p_P[Pa],p_N[Pa],y[m]\n0,0,1,1,0\n";
  EXPECT_THAT([&] { ParseLog(text, "c.csv"); }, Throws("c.csv:2:", "# key: value"));
}

TEST_F(LogFiles, ReadLogNamesAMissingFile) {
  const std::string path = PathOf("absent.csv");
  EXPECT_THAT([&] { ReadLog(path); }, ThrowsMessage<std::runtime_error>(HasSubstr(path)));
}

TEST_F(LogFiles, ReadLogReportsThePathInFormatErrors) {
  const std::string path = PathOf("bad.csv");
  std::ofstream(path) << "# pneumo.log/2\n";
  EXPECT_THAT([&] { ReadLog(path); }, Throws(path + ":1:"));
}

RigLog RandomLog(std::size_t rows, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RigLog log;
  log.rig = "virtual rig, seed 7";
  log.mass_kg = 27.0 / 3.0;
  log.supply_pressure_Pa = 700000.1;
  log.exhaust_pressure_Pa = 1.0 / 7.0 * 1e5;
  log.temperature_K = 293.15;
  log.sample_time_s = 0.004;
  log.metadata = {{"rig", "ignored: parsed value wins"},
                  {"operator", "J. Doe"},
                  {"mass_kg", "1"},
                  {"seed", "7"}};
  double t = 0.0;
  for (std::size_t i = 0; i < rows; ++i) {
    t += 0.004 * (1.0 + 0.01 * unit(rng));
    log.t_s.push_back(t);
    log.u_V.push_back(10.0 * unit(rng));
    log.p_P_Pa.push_back(4e5 + 3e5 * unit(rng));
    log.p_N_Pa.push_back(4e5 + 3e5 * unit(rng));
    log.y_m.push_back(0.25 * unit(rng));
    log.v_m_s.push_back(unit(rng));
    log.a_m_s2.push_back(20.0 * unit(rng));
    log.y_ref_m.push_back(0.25 * unit(rng));
  }
  // Values that stress the shortest round-trip: negative zero, a subnormal, extremes.
  log.u_V[0] = -0.0;
  log.v_m_s[0] = std::numeric_limits<double>::denorm_min();
  // The largest acceleration the reader accepts (model/limits.hpp; DBL_MAX is refused).
  log.a_m_s2[0] = std::nextafter(1.0e5, 0.0);
  log.y_m[0] = -std::numeric_limits<double>::min();
  log.p_P_Pa[0] = 0.1 + 0.2;
  return log;
}

TEST(LogWriter, RoundTripsBitwise) {
  const RigLog in = RandomLog(/*rows=*/1000, /*seed=*/42);
  const RigLog out = ParseLog(FormatLog(in), "round.csv");
  EXPECT_TRUE(SameBits(in.t_s, out.t_s));
  EXPECT_TRUE(SameBits(in.u_V, out.u_V));
  EXPECT_TRUE(SameBits(in.p_P_Pa, out.p_P_Pa));
  EXPECT_TRUE(SameBits(in.p_N_Pa, out.p_N_Pa));
  EXPECT_TRUE(SameBits(in.y_m, out.y_m));
  EXPECT_TRUE(SameBits(in.v_m_s, out.v_m_s));
  EXPECT_TRUE(SameBits(in.a_m_s2, out.a_m_s2));
  EXPECT_TRUE(SameBits(in.y_ref_m, out.y_ref_m));
  EXPECT_EQ(out.rig, in.rig);
  EXPECT_EQ(out.mass_kg, in.mass_kg);
  EXPECT_EQ(out.supply_pressure_Pa, in.supply_pressure_Pa);
  EXPECT_EQ(out.exhaust_pressure_Pa, in.exhaust_pressure_Pa);
  EXPECT_EQ(out.temperature_K, in.temperature_K);
  EXPECT_EQ(out.sample_time_s, in.sample_time_s);
}

TEST(LogWriter, WritesKnownMetadataInFormatsMdOrderThenUnknownKeys) {
  const std::string text = FormatLog(RandomLog(/*rows=*/2, /*seed=*/1));
  const RigLog back = ParseLog(text, "meta.csv");
  std::vector<std::string> keys;
  for (const auto& [key, value] : back.metadata) keys.push_back(key);
  EXPECT_THAT(keys,
              ElementsAre("rig",
                          "mass_kg",
                          "supply_pressure_Pa",
                          "exhaust_pressure_Pa",
                          "temperature_K",
                          "sample_time_s",
                          "operator",
                          "seed"));
  EXPECT_EQ(back.metadata[0].second, "virtual rig, seed 7");
  EXPECT_THAT(text, HasSubstr("\n# operator: J. Doe\n"));
  EXPECT_THAT(text, HasSubstr("\n# sample_time_s: 0.004\n"));
}

TEST(LogWriter, WritesTheHeaderInSiUnits) {
  const std::string text = FormatLog(RandomLog(/*rows=*/2, /*seed=*/1));
  EXPECT_TRUE(text.starts_with("# pneumo.log/1\n"));
  EXPECT_THAT(text, HasSubstr("\nt[s],u[V],p_P[Pa],p_N[Pa],y[m],v[m/s],a[m/s^2],y_ref[m]\n"));
}

TEST(LogWriter, OmitsEmptyOptionalColumnsAndAbsentMetadata) {
  RigLog log;
  log.t_s = {0.0, 0.5};
  log.u_V = {1.0, 2.0};
  log.p_P_Pa = {1e5, 2e5};
  log.p_N_Pa = {3e5, 4e5};
  log.y_m = {0.0, 0.01};
  EXPECT_EQ(FormatLog(log),
            "# pneumo.log/1\n"
            "t[s],u[V],p_P[Pa],p_N[Pa],y[m]\n"
            "0,1,100000,300000,0\n"
            "0.5,2,200000,400000,0.01\n");
  const RigLog back = ParseLog(FormatLog(log), "min.csv");
  EXPECT_TRUE(back.metadata.empty());
  EXPECT_TRUE(back.v_m_s.empty());
  EXPECT_TRUE(back.a_m_s2.empty());
  EXPECT_TRUE(back.y_ref_m.empty());
}

TEST(LogWriter, RejectsColumnsOfDifferentLengths) {
  RigLog log;
  log.t_s = {0.0, 0.5};
  log.u_V = {1.0, 2.0};
  log.p_P_Pa = {1e5, 2e5};
  log.p_N_Pa = {3e5, 4e5};
  log.y_m = {0.0, 0.01};
  log.v_m_s = {0.0};
  EXPECT_THROW(FormatLog(log), std::invalid_argument);
}

TEST_F(LogFiles, WriteLogThenReadLogGivesTheSameLog) {
  const RigLog in = RandomLog(/*rows=*/15000, /*seed=*/3);
  const std::string path = PathOf("run.csv");
  WriteLog(path, in);
  const RigLog out = ReadLog(path);
  EXPECT_EQ(out.size(), 15000u);
  EXPECT_TRUE(SameBits(in.t_s, out.t_s));
  EXPECT_TRUE(SameBits(in.y_ref_m, out.y_ref_m));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_),
                          std::filesystem::directory_iterator()),
            1);
}

}  // namespace
}  // namespace pneumo::model

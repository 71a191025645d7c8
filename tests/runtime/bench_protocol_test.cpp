#include "pneumo/model/bench_protocol.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

namespace pneumo::model {
namespace {

BenchMeasurement Sample() {
  return {.seq = 0x01020304u,
          .measurement = {.t_s = 1.25, .p_P_Pa = 401234.5, .p_N_Pa = 399876.1, .y_m = -0.125,
                          .v_m_s = 0.5, .status = kStatusEndStop | kStatusWatchdog},
          .applied_seq = 0x01020303u};
}

TEST(BenchProtocol, MeasurementRoundTrips) {
  MeasurementDatagram d;
  EncodeMeasurement(Sample(), &d);
  BenchMeasurement back;
  ASSERT_EQ(DecodeMeasurement(d, &back), DecodeStatus::kOk);
  EXPECT_EQ(back.seq, Sample().seq);
  EXPECT_EQ(back.measurement.t_s, 1.25);
  EXPECT_EQ(back.measurement.p_P_Pa, 401234.5);
  EXPECT_EQ(back.measurement.p_N_Pa, 399876.1);
  EXPECT_EQ(back.measurement.y_m, -0.125);
  EXPECT_EQ(back.measurement.v_m_s, 0.5);
  EXPECT_EQ(back.measurement.status, kStatusEndStop | kStatusWatchdog);
  EXPECT_EQ(back.applied_seq, 0x01020303u);
}

TEST(BenchProtocol, MeasurementHasTheLayoutOfFormatsMd) {
  MeasurementDatagram d;
  EncodeMeasurement(Sample(), &d);
  EXPECT_EQ(d.size(), 56u);
  EXPECT_EQ(std::memcmp(d.data(), "PNB1", 4), 0);
  EXPECT_EQ(d[4], 0x04);  // seq, little-endian
  EXPECT_EQ(d[7], 0x01);
  double t = 0.0;
  std::memcpy(&t, d.data() + 8, 8);  // the host is little-endian in CI
  EXPECT_EQ(t, 1.25);
  double y = 0.0;
  std::memcpy(&y, d.data() + 32, 8);
  EXPECT_EQ(y, -0.125);
  EXPECT_EQ(d[48], kStatusEndStop | kStatusWatchdog);
  EXPECT_EQ(d[52], 0x03) << "applied_seq at offset 52, little-endian";
  EXPECT_EQ(d[55], 0x01);
}

TEST(BenchProtocol, CommandRoundTripsWithItsLayout) {
  CommandDatagram d;
  EncodeCommand({.seq = 7, .u_V = -3.5, .flags = kCommandStop}, &d);
  EXPECT_EQ(d.size(), 24u);
  EXPECT_EQ(std::memcmp(d.data(), "PNC1", 4), 0);
  EXPECT_EQ(d[4], 7);
  EXPECT_EQ(d[16], kCommandStop);
  BenchCommand back;
  ASSERT_EQ(DecodeCommand(d, &back), DecodeStatus::kOk);
  EXPECT_EQ(back.seq, 7u);
  EXPECT_EQ(back.u_V, -3.5);
  EXPECT_EQ(back.flags, kCommandStop);
}

TEST(BenchProtocol, RejectsTheWrongSize) {
  MeasurementDatagram d;
  EncodeMeasurement(Sample(), &d);
  BenchMeasurement out;
  EXPECT_EQ(DecodeMeasurement(std::span<const std::uint8_t>(d.data(), 55), &out),
            DecodeStatus::kWrongSize);
  std::uint8_t longer[57] = {};
  std::memcpy(longer, d.data(), 56);
  EXPECT_EQ(DecodeMeasurement(longer, &out), DecodeStatus::kWrongSize);
  CommandDatagram c;
  EncodeCommand({}, &c);
  BenchCommand command;
  EXPECT_EQ(DecodeCommand(std::span<const std::uint8_t>(d.data(), 56), &command),
            DecodeStatus::kWrongSize);
  EXPECT_EQ(DecodeMeasurement(c, &out), DecodeStatus::kWrongSize);
}

TEST(BenchProtocol, RejectsTheWrongMagic) {
  MeasurementDatagram d;
  EncodeMeasurement(Sample(), &d);
  d[3] = '2';
  BenchMeasurement out;
  EXPECT_EQ(DecodeMeasurement(d, &out), DecodeStatus::kWrongMagic);
  CommandDatagram c;
  EncodeCommand({}, &c);
  c[0] = 'X';
  BenchCommand command;
  EXPECT_EQ(DecodeCommand(c, &command), DecodeStatus::kWrongMagic);
}

TEST(BenchProtocol, RejectsANonFiniteValueInAnyField) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double x : bad) {
    for (int field = 0; field < 5; ++field) {
      BenchMeasurement m = Sample();
      double* fields[] = {&m.measurement.t_s, &m.measurement.p_P_Pa, &m.measurement.p_N_Pa,
                          &m.measurement.y_m, &m.measurement.v_m_s};
      *fields[field] = x;
      MeasurementDatagram d;
      EncodeMeasurement(m, &d);
      BenchMeasurement out;
      out.seq = 99;
      EXPECT_EQ(DecodeMeasurement(d, &out), DecodeStatus::kNonFinite) << "field " << field;
      EXPECT_EQ(out.seq, 99u) << "the output is left alone";
    }
    CommandDatagram c;
    EncodeCommand({.seq = 1, .u_V = x}, &c);
    BenchCommand command;
    EXPECT_EQ(DecodeCommand(c, &command), DecodeStatus::kNonFinite);
  }
}

TEST(BenchProtocol, SeqOrderSurvivesTheWrap) {
  EXPECT_TRUE(SeqNewer(2, 1));
  EXPECT_FALSE(SeqNewer(1, 1));
  EXPECT_FALSE(SeqNewer(1, 2));
  EXPECT_TRUE(SeqNewer(0, 0xffffffffu));
  EXPECT_TRUE(SeqNewer(3, 0xfffffff0u));
}

TEST(BenchProtocol, SeqWrapsSkippingTheReservedZero) {
  EXPECT_EQ(NextSeq(1), 2u);
  EXPECT_EQ(NextSeq(0xffffffffu), 1u);
  EXPECT_EQ(SeqSteps(0, 1), 1u);
  EXPECT_EQ(SeqSteps(7, 7), 0u);
  EXPECT_EQ(SeqSteps(5, 9), 4u);
  EXPECT_EQ(SeqSteps(0xfffffffeu, 0xffffffffu), 1u);
  EXPECT_EQ(SeqSteps(0xffffffffu, 1), 1u);
  EXPECT_EQ(SeqSteps(0xfffffff0u, 3), 18u);  // 15 up to 0xffffffff, then 1, 2, 3
}

}  // namespace
}  // namespace pneumo::model

#include "pneumo/model/bench_protocol.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace pneumo::model {
namespace {

constexpr std::uint8_t kMeasurementMagic[4] = {'P', 'N', 'B', '1'};
constexpr std::uint8_t kCommandMagic[4] = {'P', 'N', 'C', '1'};

// Explicit little-endian byte order, whatever the host's.
void PutU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void PutF64(std::uint8_t* p, double v) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}
std::uint32_t GetU32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
double GetF64(const std::uint8_t* p) noexcept {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return std::bit_cast<double>(bits);
}

}  // namespace

const char* ToString(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kWrongSize: return "wrong size";
    case DecodeStatus::kWrongMagic: return "wrong magic";
    case DecodeStatus::kNonFinite: return "non-finite value";
  }
  return "?";
}

void EncodeMeasurement(const BenchMeasurement& m, MeasurementDatagram* out) noexcept {
  std::uint8_t* p = out->data();
  std::memcpy(p, kMeasurementMagic, 4);
  PutU32(p + 4, m.seq);
  PutF64(p + 8, m.measurement.t_s);
  PutF64(p + 16, m.measurement.p_P_Pa);
  PutF64(p + 24, m.measurement.p_N_Pa);
  PutF64(p + 32, m.measurement.y_m);
  PutF64(p + 40, m.measurement.v_m_s);
  PutU32(p + 48, m.measurement.status);
  PutU32(p + 52, m.applied_seq);
}

void EncodeCommand(const BenchCommand& c, CommandDatagram* out) noexcept {
  std::uint8_t* p = out->data();
  std::memcpy(p, kCommandMagic, 4);
  PutU32(p + 4, c.seq);
  PutF64(p + 8, c.u_V);
  PutU32(p + 16, c.flags);
  PutU32(p + 20, 0);
}

DecodeStatus DecodeMeasurement(std::span<const std::uint8_t> bytes,
                               BenchMeasurement* out) noexcept {
  if (bytes.size() != kMeasurementDatagramBytes) return DecodeStatus::kWrongSize;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMeasurementMagic, 4) != 0) return DecodeStatus::kWrongMagic;
  BenchMeasurement m;
  m.seq = GetU32(p + 4);
  m.measurement.t_s = GetF64(p + 8);
  m.measurement.p_P_Pa = GetF64(p + 16);
  m.measurement.p_N_Pa = GetF64(p + 24);
  m.measurement.y_m = GetF64(p + 32);
  m.measurement.v_m_s = GetF64(p + 40);
  m.measurement.status = GetU32(p + 48);
  m.applied_seq = GetU32(p + 52);
  const Measurement& x = m.measurement;
  if (!(std::isfinite(x.t_s) && std::isfinite(x.p_P_Pa) && std::isfinite(x.p_N_Pa) &&
        std::isfinite(x.y_m) && std::isfinite(x.v_m_s))) {
    return DecodeStatus::kNonFinite;
  }
  *out = m;
  return DecodeStatus::kOk;
}

DecodeStatus DecodeCommand(std::span<const std::uint8_t> bytes, BenchCommand* out) noexcept {
  if (bytes.size() != kCommandDatagramBytes) return DecodeStatus::kWrongSize;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kCommandMagic, 4) != 0) return DecodeStatus::kWrongMagic;
  BenchCommand c;
  c.seq = GetU32(p + 4);
  c.u_V = GetF64(p + 8);
  c.flags = GetU32(p + 16);
  if (!std::isfinite(c.u_V)) return DecodeStatus::kNonFinite;
  *out = c;
  return DecodeStatus::kOk;
}

}  // namespace pneumo::model

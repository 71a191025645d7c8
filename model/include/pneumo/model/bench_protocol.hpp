// `pneumo.bench/1` (formats.md, "Bench link"): the two UDP datagrams between a bench (the clock
// master) and the runtime controller, little-endian and packed.
//
//   Measurement, bench -> controller, 56 bytes: "PNB1", seq, t_s, p_P_Pa, p_N_Pa, y_m, v_m_s,
//                                               status, applied_seq
//   Command, controller -> bench, 24 bytes:     "PNC1", seq, u_V, flags, reserved
//
// The codec is the stateless half of the link: size, magic and finiteness. The session rules
// (drop an old seq, the watchdog) belong to each side. Encode and decode neither allocate nor
// throw, so both run inside real-time loops.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "pneumo/model/measurement.hpp"

namespace pneumo::model {

inline constexpr std::size_t kMeasurementDatagramBytes = 56;
inline constexpr std::size_t kCommandDatagramBytes = 24;
// Command flags.
inline constexpr std::uint32_t kCommandStop = 1u << 0;  // valves to null, the bench stops
// The watchdog of formats.md: with no valid command for this many samples the bench sets u = 0.
inline constexpr int kDefaultWatchdogSamples = 3;

using MeasurementDatagram = std::array<std::uint8_t, kMeasurementDatagramBytes>;
using CommandDatagram = std::array<std::uint8_t, kCommandDatagramBytes>;

struct BenchMeasurement {
  std::uint32_t seq{};
  Measurement measurement;
  // The seq of the command the bench applied over the period that ends with this sample; 0 when
  // none (or an older bench that does not fill it).
  std::uint32_t applied_seq{};
};

struct BenchCommand {
  std::uint32_t seq{};  // of the measurement it answers
  double u_V{};
  std::uint32_t flags{};
};

enum class DecodeStatus { kOk, kWrongSize, kWrongMagic, kNonFinite };
const char* ToString(DecodeStatus status) noexcept;

// The command's reserved word is written as 0 and ignored on reading.
void EncodeMeasurement(const BenchMeasurement& m, MeasurementDatagram* out) noexcept;
void EncodeCommand(const BenchCommand& c, CommandDatagram* out) noexcept;
// `*out` is written only when the result is kOk.
[[nodiscard]] DecodeStatus DecodeMeasurement(std::span<const std::uint8_t> bytes,
                                             BenchMeasurement* out) noexcept;
[[nodiscard]] DecodeStatus DecodeCommand(std::span<const std::uint8_t> bytes,
                                         BenchCommand* out) noexcept;

// Serial-number order of seq (RFC 1982): true when `a` comes after `b`, across the wrap at 2^32.
constexpr bool SeqNewer(std::uint32_t a, std::uint32_t b) noexcept {
  return a != b && static_cast<std::uint32_t>(a - b) < 0x80000000u;
}

// Measurement seq starts at 1 and wraps modulo 2^32 skipping 0 (reserved for the hello).
constexpr std::uint32_t NextSeq(std::uint32_t seq) noexcept {
  return seq == 0xffffffffu ? 1u : seq + 1u;
}
// How many NextSeq steps lead from `from` to `to` (`to` not older); `from` = 0 counts as the
// seq before 1, so SeqSteps(0, 1) = 1.
constexpr std::uint32_t SeqSteps(std::uint32_t from, std::uint32_t to) noexcept {
  const std::uint32_t d = to - from;
  return (to < from && from != 0) ? d - 1 : d;  // the range crossed the skipped 0
}

}  // namespace pneumo::model

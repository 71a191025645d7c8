// `pneumo.bench/1` over UDP (formats.md) to `pneumo-rig serve` or a real rig's I/O computer.
//
// One non-blocking socket, waited on with ppoll (nanosecond deadline): commands go to HOST:PORT,
// measurements are taken from HOST, whatever port they come from.
// Start() sends a hello (seq 0, u 0, flags 0) every 50 ms until the first measurement (the bench
// learns the controller's address from it), answers the first clock_window_samples - 1
// measurements with u = 0, and takes the bench's sample time as the median period of that window
// (formats.md: t_s may jitter). It returns the last one, not yet answered, with the status bits
// of the whole window. An interrupt (checked at least every 50 ms) stops a bench that has begun.
// Wait() reads every queued datagram, drops and counts the bad ones (wrong size, magic,
// non-finite value, old seq) and returns the newest valid one, or kBadSensor when any was
// non-finite; the status bits of the old ones are kept for TakeLateStatus().
#pragma once

#include <cstdint>
#include <string>

#include "pneumo/runtime/bench.hpp"

namespace pneumo::runtime {

struct UdpBenchOptions {
  std::string host{"127.0.0.1"};  // numeric IPv4
  std::uint16_t port{0};
  double connect_timeout_s{3.0};
  int clock_window_samples{16};  // measurements judged at start (64 ms at 4 ms), at least 3
};

// Parses "udp://HOST:PORT"; throws std::invalid_argument naming the text otherwise.
UdpBenchOptions ParseUdpUrl(const std::string& url);

class UdpBench final : public Bench {
 public:
  // Opens the socket; throws std::runtime_error with the system's reason when it cannot.
  explicit UdpBench(const UdpBenchOptions& options);
  ~UdpBench() override;
  UdpBench(const UdpBench&) = delete;
  UdpBench& operator=(const UdpBench&) = delete;

  BenchSample Start(const std::atomic<bool>* interrupt) override;
  double sample_time_s() const override { return sample_time_s_; }
  [[nodiscard]] WaitStatus Wait(std::int64_t deadline_ns, BenchSample* out) noexcept override;
  [[nodiscard]] bool Send(const model::BenchCommand& command) noexcept override;
  std::int64_t now_ns() const noexcept override;
  BenchCounters counters() const noexcept override { return counters_; }
  const char* description() const noexcept override { return description_.c_str(); }
  std::uint32_t TakeLateStatus() noexcept override;

 private:
  // Reads what is queued; true when *out got a new sample. Sets *bad_sensor on a non-finite one.
  bool Drain(BenchSample* out, bool* bad_sensor) noexcept;

  UdpBenchOptions options_;
  std::string description_;
  int fd_{-1};
  std::uint32_t bench_ip_{};    // network byte order
  std::uint16_t bench_port_{};  // network byte order
  double sample_time_s_{};
  bool has_last_seq_{};
  std::uint32_t last_seq_{};
  std::uint32_t late_status_{};  // of the datagrams dropped as old since TakeLateStatus()
  BenchCounters counters_;
};

}  // namespace pneumo::runtime

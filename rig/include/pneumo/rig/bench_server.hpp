// The virtual rig as a `pneumo.bench/1` bench over UDP (formats.md, "Bench link"), the clock
// master: in real time at the rig's sample time (clock_nanosleep on absolute CLOCK_MONOTONIC
// deadlines) it sends one measurement per period to the controller and applies the newest
// command.
//
// Session: the server waits for any valid command datagram (the controller's "hello", seq 0) and
// answers its sender from then on, with seq 1, 2, ... (wrapping past 2^32 - 1 to 1) and
// t_s = (k - 1) Ts for the k-th sample. At the tick of sample k it integrates the rig over
// [t_{k-1}, t_k] with the newest valid command (the one answering sample k-1 normally: the
// virtual rig takes it as applied on arrival, a transport delay << Ts), then samples the sensors
// and sends, with applied_seq that command's seq. A command whose seq is not newer than the last
// applied one is dropped, as are datagrams of the wrong size or magic or with a non-finite u
// (all counted). Watchdog: after `watchdog_samples` ticks without a valid command u = 0 and
// status bit 2 is set until commands come again. Commands are read as they arrive: a command
// with the stop flag, whatever its seq, puts u = 0 and ends the session at once (a stop as the
// first datagram: no session). With no command for idle_timeout_s, counted from the first
// measurement, the session ends: the controller is gone (also one that only said hello).
//
// Fault injection (for tests): drop a fraction of datagrams both ways, delay a fraction of the
// measurements, send NaN pressures, freeze the sensors, or stop sending, from a given seq on.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig {

struct BenchFaults {
  double drop_fraction{0.0};   // of the datagrams each way, drawn per datagram
  double delay_fraction{0.0};  // of the measurements, sent delay_ms late
  double delay_ms{0.0};
  long nan_after{-1};          // from this seq on, p_P = NaN (-1: never)
  long freeze_after{-1};       // from this seq on, the sensors repeat sample seq - 1
  long stop_after{-1};         // after sending this seq, the bench goes silent and ends
};

struct BenchServerOptions {
  std::string host{"127.0.0.1"};
  std::uint16_t port{0};            // 0: an ephemeral port, see BenchServer::port()
  double duration_s{0.0};           // of the session; 0: until the controller stops it
  double connect_timeout_s{0.0};    // waiting for a controller; 0: forever
  double idle_timeout_s{1.0};       // no command for this long: the controller is gone
  double initial_position_m{0.0};
  std::uint64_t seed{1};            // sensor noise and fault draws
  int watchdog_samples{3};
  std::uint32_t first_seq{1};       // seq of the first measurement (tests start near the wrap)
  BenchFaults faults;
};

struct BenchServerResult {
  std::uint64_t samples_sent{};
  std::uint64_t commands_applied{};
  std::uint64_t dropped_wrong_size{}, dropped_wrong_magic{}, dropped_non_finite{},
      dropped_old_seq{};
  std::uint64_t watchdog_samples{};  // ticks with u = 0 forced by the watchdog
  std::uint64_t injected_drops{}, injected_delays{};
  std::string end;                   // why the session ended
};

class BenchServer {
 public:
  // Binds the socket; throws std::runtime_error with the system's reason, std::invalid_argument
  // for bad options.
  BenchServer(const RigParams& params, const BenchServerOptions& options);
  ~BenchServer();
  BenchServer(const BenchServer&) = delete;
  BenchServer& operator=(const BenchServer&) = delete;

  std::uint16_t port() const { return port_; }
  // One session; returns when it ends or *interrupt becomes true (may be null).
  BenchServerResult Run(const std::atomic<bool>* interrupt);

 private:
  RigParams params_;
  BenchServerOptions options_;
  int fd_{-1};
  std::uint16_t port_{};
};

}  // namespace pneumo::rig

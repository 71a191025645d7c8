#include "pneumo/rig/bench_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/model/monotonic_clock.hpp"
#include "pneumo/rig/virtual_rig.hpp"

namespace pneumo::rig {
namespace {

using model::MonotonicNs;

std::runtime_error SystemError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

struct Delayed {
  std::int64_t send_ns{};
  model::MeasurementDatagram datagram{};
};

}  // namespace

BenchServer::BenchServer(const RigParams& params, const BenchServerOptions& options)
    : params_(params), options_(options) {
  const BenchFaults& f = options.faults;
  if (!(f.drop_fraction >= 0.0 && f.drop_fraction <= 1.0) ||
      !(f.delay_fraction >= 0.0 && f.delay_fraction <= 1.0) || !(f.delay_ms >= 0.0)) {
    throw std::invalid_argument("bench server: fractions must be in [0, 1], delays >= 0");
  }
  if (options.watchdog_samples < 1)
    throw std::invalid_argument("bench server: watchdog_samples must be >= 1");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(options.port);
  if (inet_pton(AF_INET, options.host.c_str(), &addr.sin_addr) != 1)
    throw std::invalid_argument("bench server: '" + options.host + "' is not a numeric IPv4 address");
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw SystemError("bench server: socket");
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const auto error = SystemError("bench server: bind " + options.host + ":" +
                                   std::to_string(options.port));
    close(fd_);
    throw error;
  }
  socklen_t length = sizeof addr;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &length);
  port_ = ntohs(addr.sin_port);
}

BenchServer::~BenchServer() {
  if (fd_ >= 0) close(fd_);
}

BenchServerResult BenchServer::Run(const std::atomic<bool>* interrupt) {
  BenchServerResult result;
  const auto interrupted = [&] { return interrupt && interrupt->load(); };
  const BenchFaults& faults = options_.faults;
  std::mt19937_64 fault_rng(options_.seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto draw = [&](double fraction) { return fraction > 0.0 && uniform(fault_rng) < fraction; };

  // Wait for the controller's first valid command.
  sockaddr_in peer{};
  const std::int64_t give_up =
      options_.connect_timeout_s > 0.0
          ? MonotonicNs() + std::llround(options_.connect_timeout_s * 1e9)
          : std::numeric_limits<std::int64_t>::max();
  for (bool connected = false; !connected;) {
    if (interrupted()) return result.end = "interrupted before a controller connected", result;
    if (MonotonicNs() >= give_up) return result.end = "no controller connected", result;
    (void)model::WaitReadableUntilNs(fd_, std::min(give_up, MonotonicNs() + 100'000'000));
    std::uint8_t buffer[model::kCommandDatagramBytes + 1];
    socklen_t length = sizeof peer;
    const ssize_t n = recvfrom(fd_, buffer, sizeof buffer, MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&peer), &length);
    if (n < 0) continue;
    model::BenchCommand hello;
    connected = model::DecodeCommand(std::span<const std::uint8_t>(
                                         buffer, std::min<std::size_t>(n, sizeof buffer)),
                                     &hello) == model::DecodeStatus::kOk &&
                static_cast<std::size_t>(n) == model::kCommandDatagramBytes;
    // A stop is honoured at once (formats.md), also before a session: the bench never starts.
    if (connected && (hello.flags & model::kCommandStop))
      return result.end = "stopped by the controller before the session started", result;
  }
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) != 0)
    throw SystemError("bench server: connect to the controller");

  VirtualRig rig(params_, {.seed = options_.seed});
  rig.Reset(options_.initial_position_m);
  const double Ts = params_.sample_time_s;
  const std::int64_t period_ns = std::llround(Ts * 1e9);
  const std::int64_t t0 = MonotonicNs() + period_ns;
  const long idle_limit = std::max(1L, std::lround(options_.idle_timeout_s / Ts));
  std::array<Delayed, 64> delayed{};
  std::size_t delayed_count = 0;
  const auto send_now = [&](const model::MeasurementDatagram& d) {
    (void)send(fd_, d.data(), d.size(), 0);
  };

  double u_V = 0.0;
  bool fresh = false, stop = false;
  // No command yet: the first with a seq (not a hello's 0) is new whatever its value, so that a
  // session starting near 2^32 applies its commands.
  bool has_command_seq = false;
  std::uint32_t last_command_seq = 0;
  std::uint32_t stop_seq = 0;
  // Reads every queued command. A stop is honoured whatever its seq (formats.md: the controller
  // may stop after a timeout, with no newer measurement to answer); others only when newer.
  const auto read_commands = [&] {
    for (;;) {
      std::uint8_t buffer[model::kCommandDatagramBytes + 1];
      const ssize_t n = recv(fd_, buffer, sizeof buffer, MSG_TRUNC);
      if (n < 0) {
        if (errno == EINTR) continue;
        return;
      }
      if (draw(faults.drop_fraction)) {
        ++result.injected_drops;
        continue;
      }
      if (static_cast<std::size_t>(n) != model::kCommandDatagramBytes) {
        ++result.dropped_wrong_size;
        continue;
      }
      model::BenchCommand c;
      switch (model::DecodeCommand(std::span<const std::uint8_t>(buffer, model::kCommandDatagramBytes), &c)) {
        case model::DecodeStatus::kOk: break;
        case model::DecodeStatus::kWrongSize: ++result.dropped_wrong_size; continue;
        case model::DecodeStatus::kWrongMagic: ++result.dropped_wrong_magic; continue;
        case model::DecodeStatus::kNonFinite: ++result.dropped_non_finite; continue;
      }
      if (c.flags & model::kCommandStop) {
        stop = true;
        stop_seq = c.seq;
        return;
      }
      if (c.seq == 0 || (has_command_seq && !model::SeqNewer(c.seq, last_command_seq))) {
        ++result.dropped_old_seq;  // a hello, or an answer to an older measurement
        continue;
      }
      has_command_seq = true;
      last_command_seq = c.seq;
      u_V = c.u_V;
      fresh = true;
      ++result.commands_applied;
    }
  };
  // Until t_ns: reads commands as they come (a stop ends the wait at once) and sends the delayed
  // measurements when they are due, in time order.
  const auto serve_until = [&](std::int64_t t_ns) {
    for (;;) {
      read_commands();
      if (stop) return;
      std::size_t best = delayed_count;
      for (std::size_t i = 0; i < delayed_count; ++i)
        if (best == delayed_count || delayed[i].send_ns < delayed[best].send_ns) best = i;
      const std::int64_t now = MonotonicNs();
      if (best != delayed_count && delayed[best].send_ns <= std::min(now, t_ns)) {
        send_now(delayed[best].datagram);
        delayed[best] = delayed[--delayed_count];
        continue;
      }
      if (now >= t_ns) return;
      const std::int64_t until =
          best != delayed_count ? std::min(t_ns, delayed[best].send_ns) : t_ns;
      (void)model::WaitReadableUntilNs(fd_, until);
    }
  };

  long ticks_without_command = 0;
  model::Measurement frozen{};
  std::uint32_t seq = options_.first_seq == 0 ? 1u : options_.first_seq;
  // Sample k (1, 2, ...) goes out at t0 + (k - 1) Ts with t_s = (k - 1) Ts; its seq counts from
  // first_seq, wrapping past 2^32 - 1 to 1. The faults are keyed on k.
  for (long k = 1;; ++k, seq = model::NextSeq(seq)) {
    const std::int64_t tick = t0 + static_cast<std::int64_t>(k - 1) * period_ns;
    serve_until(tick);
    if (stop) {
      result.end = "stopped by the controller (stop seq " + std::to_string(stop_seq) + ")";
      break;
    }
    if (interrupted()) {
      result.end = "interrupted";
      break;
    }

    if (fresh) {
      ticks_without_command = 0;
    } else if (k > 1) {  // the watchdog starts with the first measurement sent
      ++ticks_without_command;
    }
    fresh = false;
    const bool watchdog = ticks_without_command >= options_.watchdog_samples;
    if (watchdog) u_V = 0.0;
    if (watchdog && k > 1) ++result.watchdog_samples;
    if (k > 1) rig.Advance(u_V, Ts);
    // The command just integrated over [t_{k-1}, t_k] (0: none, or the watchdog's u = 0).
    const std::uint32_t applied_seq = (watchdog || k == 1) ? 0u : last_command_seq;
    // Counted from the first measurement: a controller that said hello and died ends it too.
    if (ticks_without_command >= idle_limit) {
      result.end = "no command for " + std::to_string(options_.idle_timeout_s) +
                   " s: the controller is gone";
      break;
    }
    if (options_.duration_s > 0.0 && static_cast<double>(k - 1) * Ts > options_.duration_s) {
      result.end = "duration reached";
      break;
    }
    if (faults.stop_after >= 0 && k > faults.stop_after) {
      result.end = "went silent after seq " + std::to_string(faults.stop_after) +
                   " (fault injection)";
      break;
    }

    model::Measurement m = rig.Measure();
    m.t_s = static_cast<double>(k - 1) * Ts;
    if (faults.freeze_after >= 0 && k >= faults.freeze_after) {
      const double t_s = m.t_s;
      const std::uint32_t status = m.status;
      m = frozen;
      m.t_s = t_s;
      m.status = status;
    } else {
      frozen = m;
    }
    if (faults.nan_after >= 0 && k >= faults.nan_after)
      m.p_P_Pa = std::numeric_limits<double>::quiet_NaN();
    if (watchdog) m.status |= model::kStatusWatchdog;

    model::MeasurementDatagram datagram;
    model::EncodeMeasurement({.seq = seq, .measurement = m, .applied_seq = applied_seq}, &datagram);
    ++result.samples_sent;
    if (draw(faults.drop_fraction)) {
      ++result.injected_drops;
    } else if (draw(faults.delay_fraction) && delayed_count < delayed.size()) {
      delayed[delayed_count++] = {tick + std::llround(faults.delay_ms * 1e6), datagram};
      ++result.injected_delays;
    } else {
      send_now(datagram);
    }
  }
  return result;
}

}  // namespace pneumo::rig

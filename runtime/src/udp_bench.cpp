#include "pneumo/runtime/udp_bench.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <vector>
#include <stdexcept>

#include "pneumo/model/monotonic_clock.hpp"

namespace pneumo::runtime {
namespace {

using model::MonotonicNs;

std::runtime_error SystemError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

UdpBenchOptions ParseUdpUrl(const std::string& url) {
  const std::string prefix = "udp://";
  const auto fail = [&] {
    return std::invalid_argument("--bench '" + url + "': expected udp://HOST:PORT, such as " +
                                 "udp://127.0.0.1:5555");
  };
  if (url.rfind(prefix, 0) != 0) throw fail();
  const std::string rest = url.substr(prefix.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size()) throw fail();
  UdpBenchOptions options;
  options.host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5) throw fail();
  const unsigned long value = std::stoul(port);
  if (value == 0 || value > 65535) throw fail();
  options.port = static_cast<std::uint16_t>(value);
  in_addr addr{};
  if (inet_pton(AF_INET, options.host.c_str(), &addr) != 1) throw fail();
  return options;
}

UdpBench::UdpBench(const UdpBenchOptions& options)
    : options_(options),
      description_("udp://" + options.host + ":" + std::to_string(options.port)) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(options.port);
  if (inet_pton(AF_INET, options.host.c_str(), &addr.sin_addr) != 1)
    throw std::invalid_argument(description_ + ": not a numeric IPv4 address");
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw SystemError(description_ + ": socket");
  // Not connected: formats.md does not say the bench answers from the port it listens on (an
  // I/O computer may send from another socket), so measurements are taken from its host.
  bench_ip_ = addr.sin_addr.s_addr;
  bench_port_ = addr.sin_port;
}

UdpBench::~UdpBench() {
  if (fd_ >= 0) close(fd_);
}

std::int64_t UdpBench::now_ns() const noexcept { return MonotonicNs(); }

bool UdpBench::Drain(BenchSample* out, bool* bad_sensor) noexcept {
  bool got = false;
  for (;;) {
    // One byte more than a measurement, so that a longer datagram shows as the wrong size.
    std::uint8_t buffer[model::kMeasurementDatagramBytes + 1];
    sockaddr_in from{};
    socklen_t from_length = sizeof from;
    const ssize_t n = recvfrom(fd_, buffer, sizeof buffer, MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from), &from_length);
    if (n < 0) {
      if (errno == EINTR) continue;
      // EAGAIN: nothing more queued (an unconnected socket gets no ICMP errors): the deadlines
      // deal with a bench that is not there yet, or gone.
      return got;
    }
    const auto now = MonotonicNs();
    if (from.sin_family != AF_INET || from.sin_addr.s_addr != bench_ip_) {
      ++counters_.other_sender;
      continue;
    }
    const std::size_t size = static_cast<std::size_t>(n);
    if (size != model::kMeasurementDatagramBytes) {
      ++counters_.wrong_size;
      continue;
    }
    model::BenchMeasurement m;
    const model::DecodeStatus status = model::DecodeMeasurement(
        std::span<const std::uint8_t>(buffer, model::kMeasurementDatagramBytes), &m);
    switch (status) {
      case model::DecodeStatus::kOk: break;
      case model::DecodeStatus::kWrongSize: ++counters_.wrong_size; continue;
      case model::DecodeStatus::kWrongMagic: ++counters_.wrong_magic; continue;
      case model::DecodeStatus::kNonFinite:
        ++counters_.non_finite;
        *bad_sensor = true;
        continue;
    }
    if (has_last_seq_ && !model::SeqNewer(m.seq, last_seq_)) {
      ++counters_.old_seq;
      late_status_ |= m.measurement.status;
      continue;
    }
    if (got) {  // the one kept so far is overtaken by a newer one in the same queue
      ++counters_.old_seq;
      late_status_ |= out->measurement.status;
    }
    has_last_seq_ = true;
    last_seq_ = m.seq;
    out->seq = m.seq;
    out->measurement = m.measurement;
    out->applied_seq = m.applied_seq;
    out->arrival_ns = now;
    got = true;
  }
}

WaitStatus UdpBench::Wait(std::int64_t deadline_ns, BenchSample* out) noexcept {
  for (;;) {
    bool bad_sensor = false;
    const std::uint64_t received_before = counters_.received;
    const bool got = Drain(out, &bad_sensor);
    // A non-finite measurement is a sensor fault even when a valid one follows it in the queue.
    if (bad_sensor) return WaitStatus::kBadSensor;
    if (got) {
      counters_.received = received_before + 1;
      return WaitStatus::kSample;
    }
    if (deadline_ns - MonotonicNs() <= 0) return WaitStatus::kTimeout;
    if (model::WaitReadableUntilNs(fd_, deadline_ns) == model::WaitResult::kError)
      return WaitStatus::kClosed;
  }
}

std::uint32_t UdpBench::TakeLateStatus() noexcept {
  const std::uint32_t s = late_status_;
  late_status_ = 0;
  return s;
}

bool UdpBench::Send(const model::BenchCommand& command) noexcept {
  model::CommandDatagram datagram;
  model::EncodeCommand(command, &datagram);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = bench_ip_;
  to.sin_port = bench_port_;
  for (;;) {
    const ssize_t n = sendto(fd_, datagram.data(), datagram.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (n == static_cast<ssize_t>(datagram.size())) return true;
    if (n < 0 && errno == EINTR) continue;
    ++counters_.send_failed;  // EAGAIN (never waited for)
    return false;
  }
}

BenchSample UdpBench::Start(const std::atomic<bool>* interrupt) {
  const std::int64_t start = MonotonicNs();
  const std::int64_t give_up = start + std::llround(options_.connect_timeout_s * 1e9);
  std::int64_t next_hello = start;
  const int window = std::max(options_.clock_window_samples, 3);
  std::vector<BenchSample> got;
  got.reserve(static_cast<std::size_t>(window));
  // Once a hello is out the bench may have begun (pneumo-rig serve starts on it): a refusal
  // stops it too (its watchdog only nulls the valves). A stop is honoured whatever its seq.
  bool said_hello = false;
  const auto stop_seq = [&] { return got.empty() ? 0u : model::NextSeq(got.back().seq); };
  const auto fail = [&](const std::string& why) {
    if (said_hello) SendStop(this, stop_seq());
    return std::runtime_error(description_ + ": " + why);
  };
  for (;;) {
    // Checked at least every 50 ms (the hellos' period) or every measurement.
    if (interrupt != nullptr && interrupt->load()) {
      if (said_hello) SendStop(this, stop_seq());
      throw StartInterrupted(description_ + ": interrupted during the session start" +
                             (said_hello ? std::string(" (the bench was sent a stop)")
                                         : " (before the first hello)"));
    }
    const std::int64_t now = MonotonicNs();
    if (now >= give_up) {
      throw fail(got.empty() ? "no measurement from the bench within " +
                                   std::to_string(options_.connect_timeout_s) +
                                   " s (is pneumo-rig serve running on that port?" +
                                   (counters_.other_sender > 0
                                        ? " " + std::to_string(counters_.other_sender) +
                                              " datagrams came from other hosts, dropped"
                                        : std::string()) +
                                   ")"
                             : "only " + std::to_string(got.size()) + " of " +
                                   std::to_string(window) + " measurements within " +
                                   std::to_string(options_.connect_timeout_s) + " s");
    }
    if (got.empty() && now >= next_hello) {
      (void)Send({.seq = 0, .u_V = 0.0, .flags = 0});  // hello: the bench learns our address
      said_hello = true;
      next_hello = now + 50'000'000;
    }
    BenchSample s;
    const WaitStatus w = Wait(got.empty() ? std::min(give_up, next_hello) : give_up, &s);
    if (w == WaitStatus::kBadSensor) throw fail("the bench sends non-finite measurements");
    if (w != WaitStatus::kSample) continue;
    got.push_back(s);
    if (static_cast<int>(got.size()) == window) break;
    (void)Send({.seq = s.seq, .u_V = 0.0, .flags = 0});  // valves at null while the clock is judged
  }
  // formats.md: the period over a window (median), never from two timestamps; t_s may jitter.
  std::vector<double> periods;
  for (std::size_t k = 1; k < got.size(); ++k) {
    const std::uint32_t steps = model::SeqSteps(got[k - 1].seq, got[k].seq);
    periods.push_back((got[k].measurement.t_s - got[k - 1].measurement.t_s) / steps);
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  // The window's status bits count (formats.md): a fault there trips the loop's first sample.
  for (const BenchSample& s : got) got.back().measurement.status |= s.measurement.status;
  sample_time_s_ = periods[periods.size() / 2];
  if (!(sample_time_s_ > 0.0) || !std::isfinite(sample_time_s_))
    throw fail("the bench's clock t_s does not increase");
  return got.back();
}

}  // namespace pneumo::runtime

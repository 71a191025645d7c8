// UdpBench against a test socket playing the bench: what it keeps of the datagrams it drops, and
// how it starts a session. Loopback delivers a datagram before sendto returns, so what the test
// sent is queued when the bench reads: no timing in the assertions.
#include "pneumo/runtime/udp_bench.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <future>
#include <limits>
#include <optional>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/runtime/gains_gate.hpp"
#include "pneumo/runtime/session.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

// A bound socket on an ephemeral loopback port; learns the controller's address from its
// first command.
class FakeBench {
 public:
  FakeBench() {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    socklen_t length = sizeof addr;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &length);
    port_ = ntohs(addr.sin_port);
  }
  ~FakeBench() { close(fd_); }
  std::uint16_t port() const { return port_; }

  // The next command (within 5 s), remembering its sender.
  std::optional<model::BenchCommand> Receive() {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 5000) <= 0) return std::nullopt;
    model::CommandDatagram d;
    socklen_t length = sizeof peer_;
    if (recvfrom(fd_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&peer_), &length) !=
        static_cast<ssize_t>(d.size()))
      return std::nullopt;
    model::BenchCommand c;
    if (model::DecodeCommand(d, &c) != model::DecodeStatus::kOk) return std::nullopt;
    return c;
  }
  // Sends a measurement from another socket (another port) of the same host.
  void SendFromAnotherPort(std::uint32_t seq, double t_s) {
    const int other = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    model::MeasurementDatagram d;
    model::EncodeMeasurement({.seq = seq, .measurement = {.t_s = t_s, .p_P_Pa = 4e5,
                                                           .p_N_Pa = 4e5, .y_m = -0.125}},
                             &d);
    (void)sendto(other, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
                 sizeof peer_);
    close(other);
  }
  void Send(std::uint32_t seq, double t_s, std::uint32_t status = 0, double p_P_Pa = 4e5) {
    model::MeasurementDatagram d;
    model::EncodeMeasurement({.seq = seq,
                              .measurement = {.t_s = t_s, .p_P_Pa = p_P_Pa, .p_N_Pa = 4e5,
                                              .y_m = -0.125, .v_m_s = 0.0, .status = status}},
                             &d);
    (void)sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
                 sizeof peer_);
  }

 private:
  int fd_{-1};
  std::uint16_t port_{};
  sockaddr_in peer_{};
};

std::int64_t Soon(const UdpBench& bench) { return bench.now_ns() + 2'000'000'000; }

TEST(UdpBench, KeepsTheStatusBitsOfALateMeasurement) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  ASSERT_TRUE(bench.Send({.seq = 0}));
  ASSERT_TRUE(fake.Receive());
  fake.Send(6, 0.020);
  fake.Send(5, 0.016, model::kStatusEndStop);  // arrives after its successor
  BenchSample s;
  ASSERT_EQ(bench.Wait(Soon(bench), &s), WaitStatus::kSample);
  EXPECT_EQ(s.seq, 6u);
  EXPECT_EQ(bench.counters().old_seq, 1u);
  EXPECT_EQ(bench.TakeLateStatus(), model::kStatusEndStop);
  EXPECT_EQ(bench.TakeLateStatus(), 0u) << "taken once";
}

TEST(UdpBench, KeepsTheStatusBitsOfAnOvertakenMeasurement) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  ASSERT_TRUE(bench.Send({.seq = 0}));
  ASSERT_TRUE(fake.Receive());
  fake.Send(7, 0.024, model::kStatusEndStop);
  fake.Send(8, 0.028);  // both queued: 8 is returned, 7 overtaken
  BenchSample s;
  ASSERT_EQ(bench.Wait(Soon(bench), &s), WaitStatus::kSample);
  EXPECT_EQ(s.seq, 8u);
  EXPECT_EQ(bench.TakeLateStatus(), model::kStatusEndStop);
}

// formats.md does not say the bench answers from the port it listens on: an I/O computer may
// send its measurements from another socket.
TEST(UdpBench, TakesMeasurementsFromAnotherPortOfTheBenchsHost) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  ASSERT_TRUE(bench.Send({.seq = 0}));
  ASSERT_TRUE(fake.Receive());
  fake.SendFromAnotherPort(1, 0.0);
  BenchSample s;
  ASSERT_EQ(bench.Wait(Soon(bench), &s), WaitStatus::kSample);
  EXPECT_EQ(s.seq, 1u);
  ASSERT_TRUE(bench.Send({.seq = 1, .u_V = 0.5}));
  const auto answer = fake.Receive();
  ASSERT_TRUE(answer) << "commands still go to the bench's port";
  EXPECT_EQ(answer->seq, 1u);
}

// The controller may stop on a non-finite measurement (formats.md): one queued before a valid
// one is not hidden by it.
TEST(UdpBench, ANonFiniteMeasurementIsABadSensorEvenWhenAValidOneFollows) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  ASSERT_TRUE(bench.Send({.seq = 0}));
  ASSERT_TRUE(fake.Receive());
  fake.Send(100, 0.396, 0, std::numeric_limits<double>::quiet_NaN());
  fake.Send(101, 0.400);
  BenchSample s;
  EXPECT_EQ(bench.Wait(Soon(bench), &s), WaitStatus::kBadSensor);
  EXPECT_EQ(bench.counters().non_finite, 1u);
}

// Plays the bench's side of Start(): hellos until the first measurement, then one measurement
// per answer, with t_s from `t_of(k)` for the k-th. Returns the commands received.
std::vector<model::BenchCommand> PlayStart(FakeBench* fake, int window,
                                           double (*t_of)(int k),
                                           std::uint32_t (*status_of)(int k) = nullptr,
                                           std::atomic<bool>* interrupt_after_3 = nullptr) {
  std::vector<model::BenchCommand> commands;
  for (int hellos = 0; hellos < 2; ++hellos) {  // the second comes 50 ms after the first
    const auto c = fake->Receive();
    if (!c) return commands;
    commands.push_back(*c);
  }
  for (int k = 1; k <= window; ++k) {
    fake->Send(static_cast<std::uint32_t>(k), t_of(k), status_of ? status_of(k) : 0u);
    if (k == window) break;  // Start returns the last one unanswered
    for (;;) {  // a third hello may still be queued
      const auto c = fake->Receive();
      if (!c) return commands;
      commands.push_back(*c);
      if (c->seq != 0) break;
    }
    if (k == 3 && interrupt_after_3 != nullptr) {  // Ctrl-C once the bench has begun
      interrupt_after_3->store(true);
      fake->Send(4, t_of(4));  // Start may see the flag before or after it answers this one
      for (int stops = 0; stops < kStopRepeats;) {
        const auto c = fake->Receive();
        if (!c) break;
        commands.push_back(*c);
        stops += (c->flags & model::kCommandStop) != 0;
      }
      return commands;
    }
  }
  return commands;
}

// +-3 % of the period on each timestamp, in no regular pattern.
double Jittery(int k) {
  static const double e[] = {0.03, -0.03, 0.01, -0.02, 0.03, 0.0, -0.03, 0.02};
  return 0.004 * ((k - 1) + e[k % 8]);
}
double FiveMs(int k) { return 0.005 * (k - 1); }

TEST(UdpBench, SaysHelloUntilTheFirstMeasurementThenHoldsTheValvesAtNull) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port(), .clock_window_samples = 16});
  auto started = std::async(std::launch::async, [&] { return bench.Start(nullptr); });
  const auto commands = PlayStart(&fake, 16, Jittery);
  const BenchSample last = started.get();
  ASSERT_GE(commands.size(), 2u + 15u);
  EXPECT_EQ(commands[0].seq, 0u);
  EXPECT_EQ(commands[1].seq, 0u) << "hellos are repeated until a measurement comes";
  std::uint32_t answered = 0;
  for (const auto& c : commands) {
    EXPECT_EQ(c.u_V, 0.0);
    EXPECT_EQ(c.flags, 0u);
    if (c.seq != 0) {
      EXPECT_EQ(c.seq, ++answered) << "each measurement answered once, in order";
    }
  }
  EXPECT_EQ(answered, 15u);
  EXPECT_EQ(last.seq, 16u) << "the last of the window is left for the loop";
}

// formats.md: a measurement's status bits count, also in the start window.
TEST(UdpBench, AFaultInTheStartWindowReachesTheLoopsFirstSample) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port(), .clock_window_samples = 16});
  auto started = std::async(std::launch::async, [&] { return bench.Start(nullptr); });
  (void)PlayStart(&fake, 16, Jittery,
                  [](int k) { return k == 3 ? model::kStatusSensorFault : 0u; });
  const BenchSample last = started.get();
  EXPECT_EQ(last.seq, 16u);
  EXPECT_EQ(last.measurement.status, model::kStatusSensorFault);
}

TEST(UdpBench, ACtrlCDuringTheStartStopsTheBenchThatHasBegun) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port(), .clock_window_samples = 16});
  std::atomic<bool> interrupt{false};
  auto started = std::async(std::launch::async, [&] { return bench.Start(&interrupt); });
  const auto commands = PlayStart(&fake, 16, Jittery, nullptr, &interrupt);
  EXPECT_THROW((void)started.get(), StartInterrupted);
  ASSERT_GE(commands.size(), 2u);
  const model::BenchCommand& stop = commands.back();
  EXPECT_EQ(stop.flags, model::kCommandStop);
  for (const auto& c : commands) {
    if (c.flags == 0 && c.seq != 0) {
      EXPECT_TRUE(model::SeqNewer(stop.seq, c.seq)) << "the stop is newer than answer " << c.seq;
    }
  }
  for (const auto& c : commands) {
    if (c.flags == 0) {
      EXPECT_EQ(c.u_V, 0.0) << "no control command before the loop";
    }
  }
}

// pneumo-rig serve starts a session on the hello: a Ctrl-C before any measurement stops it.
TEST(UdpBench, ACtrlCAfterTheHelloSendsAStop) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  std::atomic<bool> interrupt{false};
  auto started = std::async(std::launch::async, [&] { return bench.Start(&interrupt); });
  const auto hello = fake.Receive();
  ASSERT_TRUE(hello);
  EXPECT_EQ(hello->flags, 0u);
  interrupt.store(true);
  std::optional<model::BenchCommand> c;
  while ((c = fake.Receive()) && c->flags == 0) {  // a hello sent before the flag was seen
  }
  ASSERT_TRUE(c) << "no stop";
  EXPECT_EQ(c->flags, model::kCommandStop);
  EXPECT_THROW((void)started.get(), StartInterrupted);
}

TEST(UdpBench, ACtrlCBeforeAnyMeasurementEndsTheStart) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port()});
  std::atomic<bool> interrupt{true};
  EXPECT_THROW((void)bench.Start(&interrupt), StartInterrupted);
}

TEST(UdpBench, JudgesAJitteryClockByTheMedianPeriod) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port(), .clock_window_samples = 16});
  auto started = std::async(std::launch::async, [&] { return bench.Start(nullptr); });
  (void)PlayStart(&fake, 16, Jittery);
  (void)started.get();
  EXPECT_NEAR(bench.sample_time_s(), 0.004, 0.004 * 0.02);
  EXPECT_NO_THROW(CheckSampleTime(test::CertifiedGains(), "gains.json", bench.sample_time_s()));
}

TEST(UdpBench, ABenchAtAnotherPeriodIsRefusedAndStopped) {
  FakeBench fake;
  UdpBench bench({.host = "127.0.0.1", .port = fake.port(), .clock_window_samples = 16});
  SessionOptions options;
  options.gate.allow_unverified = true;
  auto session = std::async(std::launch::async, [&] {
    return RunSession(&bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(),
                      options, nullptr);
  });
  (void)PlayStart(&fake, 16, FiveMs);
  try {
    (void)session.get();
    FAIL() << "accepted a 5 ms bench for 4 ms gains";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hand.json: /controller/sample_time_s: 0.004 s, but the "
                                    "bench samples every 0.005 s"));
  }
  const auto stop = fake.Receive();
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->flags, model::kCommandStop);
  EXPECT_EQ(stop->seq, 16u);
}

}  // namespace
}  // namespace pneumo::runtime

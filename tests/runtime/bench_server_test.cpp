// The virtual bench server (pneumo-rig serve) against a test socket playing the controller, and
// against the real controller over loopback. The outcomes asserted do not depend on timing: the
// sessions end on the controller's stop, or on a timeout far longer than the test needs.
#include "pneumo/rig/bench_server.hpp"

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <future>
#include <optional>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/runtime/session.hpp"
#include "pneumo/runtime/udp_bench.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::rig {
namespace {

using ::testing::HasSubstr;

// A UDP socket connected to the server, as a controller's.
class Peer {
 public:
  explicit Peer(std::uint16_t port) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  }
  ~Peer() { close(fd_); }
  void Send(const model::BenchCommand& c) {
    model::CommandDatagram d;
    model::EncodeCommand(c, &d);
    (void)send(fd_, d.data(), d.size(), 0);
  }
  // The next measurement that decodes (a non-finite one ends it: its seq in *non_finite_seq),
  // or nothing within 5 s (the server ended).
  std::optional<model::BenchMeasurement> ReceiveRaw(int* non_finite_seq) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 5000) <= 0) return std::nullopt;
    model::MeasurementDatagram d;
    if (recv(fd_, d.data(), d.size(), 0) != static_cast<ssize_t>(d.size())) return std::nullopt;
    model::BenchMeasurement m;
    const model::DecodeStatus status = model::DecodeMeasurement(d, &m);
    if (status == model::DecodeStatus::kNonFinite && non_finite_seq != nullptr)
      *non_finite_seq = static_cast<int>(d[4] | d[5] << 8 | d[6] << 16 | d[7] << 24);
    if (status != model::DecodeStatus::kOk) return std::nullopt;
    return m;
  }
  // The next measurement, or nothing within 5 s (the server ended).
  std::optional<model::BenchMeasurement> Receive() {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 5000) <= 0) return std::nullopt;
    model::MeasurementDatagram d;
    if (recv(fd_, d.data(), d.size(), 0) != static_cast<ssize_t>(d.size())) return std::nullopt;
    model::BenchMeasurement m;
    if (model::DecodeMeasurement(d, &m) != model::DecodeStatus::kOk) return std::nullopt;
    return m;
  }

 private:
  int fd_{-1};
};

BenchServerOptions Options() {
  BenchServerOptions o;
  o.connect_timeout_s = 10.0;
  o.idle_timeout_s = 5.0;  // ends a session whose stop was dropped, long after the test's steps
  o.initial_position_m = -0.125;
  return o;
}

TEST(BenchServer, HonoursAStopWithAnAlreadyAnsweredSeq) {
  BenchServer server(DefaultRigParams(), Options());
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  Peer peer(server.port());
  peer.Send({.seq = 0});  // hello
  const auto first = peer.Receive();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->seq, 1u) << "measurement seq starts at 1";
  peer.Send({.seq = first->seq, .u_V = 0.5});
  peer.Send({.seq = first->seq, .u_V = 0.0, .flags = model::kCommandStop});  // seq already used
  const BenchServerResult r = session.get();
  EXPECT_THAT(r.end, HasSubstr("stopped by the controller"));
}

TEST(BenchServer, HonoursAStopWithSeqZeroBeforeAnyAnswer) {
  BenchServer server(DefaultRigParams(), Options());
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  Peer peer(server.port());
  peer.Send({.seq = 0});
  ASSERT_TRUE(peer.Receive());
  peer.Send({.seq = 0, .u_V = 0.0, .flags = model::kCommandStop});
  EXPECT_THAT(session.get().end, HasSubstr("stopped by the controller"));
}

// formats.md: a stop is honoured at once, whatever its seq: as the first datagram too.
TEST(BenchServer, AStopBeforeTheSessionStartsNone) {
  BenchServerOptions o = Options();
  o.duration_s = 2.0;  // were the stop taken as a hello, the session would end here, not hang
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  Peer peer(server.port());
  peer.Send({.seq = 0, .u_V = 0.0, .flags = model::kCommandStop});
  const BenchServerResult r = session.get();
  EXPECT_THAT(r.end, HasSubstr("stopped by the controller before the session started"));
  EXPECT_EQ(r.samples_sent, 0u);
}

// A controller that said hello and died: the server's idle timeout, from the first measurement.
TEST(BenchServer, AControllerGoneAfterItsHelloEndsTheSession) {
  BenchServerOptions o = Options();
  o.idle_timeout_s = 0.2;
  o.duration_s = 2.0;  // else a server that waits for a first command would never end
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  Peer peer(server.port());
  peer.Send({.seq = 0});
  const BenchServerResult r = session.get();
  EXPECT_THAT(r.end, HasSubstr("the controller is gone"));
  EXPECT_EQ(r.commands_applied, 0u);
  EXPECT_EQ(r.samples_sent, 50u) << "0.2 s at 4 ms: the first sample and 50 ticks without";
}

TEST(BenchServer, ReportsTheAppliedCommandAndWrapsSeqPastZero) {
  BenchServerOptions o = Options();
  o.first_seq = 0xfffffffeu;
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  Peer peer(server.port());
  peer.Send({.seq = 0});
  std::vector<model::BenchMeasurement> got;
  for (int i = 0; i < 4; ++i) {
    const auto m = peer.Receive();
    ASSERT_TRUE(m);
    got.push_back(*m);
    peer.Send({.seq = m->seq, .u_V = 0.0});
  }
  peer.Send({.seq = got.back().seq, .u_V = 0.0, .flags = model::kCommandStop});
  EXPECT_EQ(got[0].seq, 0xfffffffeu);
  EXPECT_EQ(got[1].seq, 0xffffffffu);
  EXPECT_EQ(got[2].seq, 1u) << "seq 0 is skipped";
  EXPECT_EQ(got[3].seq, 2u);
  EXPECT_EQ(got[0].applied_seq, 0u) << "nothing applied before the first sample";
  // Every answer reached the server before the stop (one loopback socket, in order), and each
  // was newer than the last: none dropped, also 0xfffffffe, the first, against no command yet.
  const BenchServerResult r = session.get();
  EXPECT_EQ(r.commands_applied, 4u);
  EXPECT_EQ(r.dropped_old_seq, 0u) << "the hello opened the session; no answer was old";
  // Each answer reached the server long before the next tick (loopback), unless the host
  // stalled: then the bench held the previous command, never a newer one.
  for (std::size_t k = 1; k < got.size(); ++k) {
    if (got[k].applied_seq == 0) continue;  // the watchdog's, after a stall
    EXPECT_LE(model::SeqSteps(got[k].applied_seq, got[k].seq), 3u);
    EXPECT_GE(model::SeqSteps(got[k].applied_seq, got[k].seq), 1u);
  }
}

// The fault injection, in lockstep with a test socket: what each sample carries from seq N on.
std::vector<model::BenchMeasurement> PlayLockstep(BenchServer* server, int samples,
                                                  int* non_finite_at = nullptr) {
  Peer peer(server->port());
  peer.Send({.seq = 0});
  std::vector<model::BenchMeasurement> got;
  for (int i = 0; i < samples; ++i) {
    const auto m = peer.ReceiveRaw(non_finite_at);
    if (!m) break;
    got.push_back(*m);
    peer.Send({.seq = m->seq, .u_V = 0.0});
  }
  peer.Send({.seq = got.empty() ? 0u : got.back().seq, .flags = model::kCommandStop});
  return got;
}

TEST(BenchServer, NanAfterSendsANonFiniteMeasurementFromThatSeq) {
  BenchServerOptions o = Options();
  o.faults.nan_after = 5;
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  int non_finite_at = 0;
  const auto got = PlayLockstep(&server, 10, &non_finite_at);
  (void)session.get();
  EXPECT_EQ(got.size(), 4u) << "seq 1 ... 4 decode";
  EXPECT_EQ(non_finite_at, 5);
}

TEST(BenchServer, FreezeAfterRepeatsTheSensorsFromThatSeq) {
  BenchServerOptions o = Options();
  o.faults.freeze_after = 5;
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  const auto got = PlayLockstep(&server, 8);
  (void)session.get();
  ASSERT_EQ(got.size(), 8u);
  for (std::size_t k = 4; k < got.size(); ++k) {
    EXPECT_EQ(got[k].measurement.p_P_Pa, got[3].measurement.p_P_Pa) << k;
    EXPECT_EQ(got[k].measurement.y_m, got[3].measurement.y_m) << k;
  }
  EXPECT_NE(got[3].measurement.p_P_Pa, got[2].measurement.p_P_Pa) << "noise before the freeze";
}

TEST(BenchServer, StopAfterGoesSilentAfterThatSeq) {
  BenchServerOptions o = Options();
  o.faults.stop_after = 6;
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  const auto got = PlayLockstep(&server, 10);
  const BenchServerResult r = session.get();
  EXPECT_EQ(got.size(), 6u);
  EXPECT_THAT(r.end, HasSubstr("went silent after seq 6"));
}

// `pneumo-rig serve --nan-after N` against the controller: the NaN datagram is dropped, the
// controller trips and stops the bench with a seq the bench has not seen answered.
TEST(BenchServer, TheControllersStopAfterANonFiniteMeasurementReachesTheBench) {
  BenchServerOptions o = Options();
  o.faults.nan_after = 40;
  BenchServer server(DefaultRigParams(), o);
  auto session = std::async(std::launch::async, [&] { return server.Run(nullptr); });
  runtime::UdpBench bench({.host = "127.0.0.1", .port = server.port(), .connect_timeout_s = 10.0});
  runtime::SessionOptions options;
  options.gate.allow_unverified = true;
  const runtime::RunReport r = runtime::RunSession(
      &bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(), options, nullptr);
  EXPECT_EQ(r.stop, runtime::StopKind::kTripped);
  const BenchServerResult served = session.get();
  EXPECT_THAT(served.end, HasSubstr("stopped by the controller"))
      << "controller: " << r.StopMessage();
}

}  // namespace
}  // namespace pneumo::rig

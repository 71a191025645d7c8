// UdpBench against a test socket playing the bench: what it keeps of the datagrams it drops, and
// how it starts a session. Loopback delivers a datagram before sendto returns, so what the test
// sent is queued when the bench reads: no timing in the assertions.
#include "pneumo/runtime/udp_bench.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <future>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/bench_protocol.hpp"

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
  void Send(std::uint32_t seq, double t_s, std::uint32_t status = 0) {
    model::MeasurementDatagram d;
    model::EncodeMeasurement({.seq = seq,
                              .measurement = {.t_s = t_s, .p_P_Pa = 4e5, .p_N_Pa = 4e5,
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

}  // namespace
}  // namespace pneumo::runtime

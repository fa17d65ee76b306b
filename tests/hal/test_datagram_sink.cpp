// The datagram event sink against the listener: the same lines in order, drops counted when the receiver
// cannot take them, remote and oversized destinations refused at open, no allocation per line.
#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "firmware_like/alloc_counter.hpp"
#include "hal/common/datagram_sink.hpp"
#include "tests/hal/socket_support.hpp"
#include "tools/listen/listener.hpp"

using namespace taskrec;

namespace {

std::vector<std::string> event_lines(std::size_t n) {
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < n; ++k)
    lines.push_back("{\"type\":\"frame\",\"seq\":" + std::to_string(k) + ",\"pad\":\"" + std::string(k % 50, 'x') + "\"}");
  return lines;
}

void sends_every_line_in_order(const std::string& uri) {
  tools::EventListener listener;
  listener.open(uri, false);
  hal::DatagramEventSink sink;
  std::string error;
  REQUIRE_MESSAGE(sink.open(uri, false, 16384, error), error);
  // Bursts of eight lines, each read before the next: a Unix socket queues only
  // net.unix.max_dgram_qlen (10 by default) datagrams for a receiver.
  const auto lines = event_lines(200);
  std::size_t allocations = 0;
  for (std::size_t k = 0; k < lines.size(); k += 8) {
    const std::size_t before = allocation_count();
    for (std::size_t j = k; j < k + 8 && j < lines.size(); ++j) CHECK(sink.write_line(lines[j]));
    allocations += allocation_count() - before;
    for (std::size_t j = k; j < k + 8 && j < lines.size(); ++j) {
      const auto got = listener.receive(1000);
      REQUIRE(got.has_value());
      CHECK(*got == lines[j] + "\n");
      CHECK_FALSE(listener.follow(*got).has_value());
    }
  }
  CHECK(allocations == 0);
  CHECK(sink.sent() == lines.size());
  CHECK(sink.dropped() == 0);
  CHECK(listener.lost() == 0);
}

}  // namespace

TEST_CASE("datagram addresses: udp://HOST:PORT and unix:PATH parse, anything else is refused by name") {
  hal::DatagramAddress a;
  std::string error;
  REQUIRE(hal::parse_datagram_address("udp://127.0.0.1:9000", a, error));
  CHECK(a.kind == hal::DatagramAddress::Kind::kUdp);
  CHECK(a.ipv4_host_order == 0x7f000001u);
  CHECK(a.port == 9000);
  CHECK(a.loopback());
  REQUIRE(hal::parse_datagram_address("udp://localhost:1", a, error));
  CHECK(a.loopback());
  REQUIRE(hal::parse_datagram_address("udp://192.0.2.7:65535", a, error));
  CHECK_FALSE(a.loopback());
  REQUIRE(hal::parse_datagram_address("unix:/run/taskrec/events", a, error));
  CHECK(a.kind == hal::DatagramAddress::Kind::kUnix);
  CHECK(a.path == "/run/taskrec/events");
  for (const char* bad : {"udp://127.0.0.1", "udp://127.0.0.1:0", "udp://127.0.0.1:65536", "udp://127.0.0.256:9",
                          "udp://127.0.0:9", "udp://host.example:9", "udp://127.0.0.1:9x", "unix:", "tcp://1.2.3.4:5",
                          "events.jsonl"}) {
    CAPTURE(bad);
    error.clear();
    CHECK_FALSE(hal::parse_datagram_address(bad, a, error));
    CHECK(error.find("events address") != std::string::npos);
  }
  CHECK_FALSE(hal::parse_datagram_address("unix:" + std::string(200, 'p'), a, error));
  CHECK(error.find("at most") != std::string::npos);
  CHECK(hal::is_datagram_uri("udp://127.0.0.1:9"));
  CHECK(hal::is_datagram_uri("unix:/tmp/x"));
  CHECK_FALSE(hal::is_datagram_uri("out/events.jsonl"));
}

TEST_CASE("datagram sink: a Unix socket receives every line in order, without a gap or an allocation") {
  sends_every_line_in_order("unix:" + testing::temp_path("events.sock").string());
}

TEST_CASE("datagram sink: a UDP listener on loopback receives every line in order") {
  sends_every_line_in_order("udp://127.0.0.1:" + std::to_string(testing::free_udp_port()));
}

TEST_CASE("datagram sink: with no listener bound every line is dropped and counted, none blocks") {
  const std::string uri = "unix:" + testing::temp_path("nobody.sock").string();
  hal::DatagramEventSink sink;
  std::string error;
  REQUIRE(sink.open(uri, false, 16384, error));
  const auto lines = event_lines(50);
  for (const auto& l : lines) CHECK(sink.write_line(l));
  CHECK(sink.sent() == 0);
  CHECK(sink.dropped() == 50);
}

TEST_CASE("datagram sink: a receiver that stops reading loses lines, and the sender's count equals its gaps") {
  const std::string uri = "unix:" + testing::temp_path("slow.sock").string();
  tools::EventListener listener;
  listener.open(uri, false);
  hal::DatagramEventSink sink;
  std::string error;
  REQUIRE(sink.open(uri, false, 16384, error));
  // Far more than a receive queue holds, written without reading: the queue fills, then lines drop.
  const auto lines = event_lines(20000);
  for (const auto& l : lines) CHECK(sink.write_line(l));
  CHECK(sink.dropped() > 0);
  CHECK(sink.sent() + sink.dropped() == lines.size());
  // One more line after the queue drained reveals the loss at the end as a gap too.
  std::uint64_t got = 0;
  while (const auto text = listener.receive(0)) {
    listener.follow(*text);
    ++got;
  }
  CHECK(got == sink.sent());
  CHECK(sink.write_line("{\"type\":\"stats\",\"seq\":" + std::to_string(lines.size()) + "}"));
  const auto last = listener.receive(1000);
  REQUIRE(last.has_value());
  listener.follow(*last);
  CHECK(listener.lost() == sink.dropped());
}

TEST_CASE("datagram sink: a destination off this machine needs allow_remote, an oversized line is refused at open") {
  hal::DatagramEventSink sink;
  std::string error;
  CHECK_FALSE(sink.open("udp://192.0.2.7:9000", false, 16384, error));
  CHECK(error.find("--events-remote") != std::string::npos);
  CHECK_FALSE(sink.open("udp://127.0.0.1:9000", false, 70000, error));
  CHECK(error.find("more than one UDP datagram carries (65507)") != std::string::npos);
  hal::DatagramEventSink unix_sink;
  CHECK_FALSE(unix_sink.open("unix:" + testing::temp_path("big.sock").string(), false, 64u << 20, error));
  CHECK(error.find("send buffer") != std::string::npos);
  hal::DatagramEventSink ok;
  REQUIRE(ok.open("udp://127.0.0.1:9", false, 16384, error));
  CHECK_FALSE(ok.write_line(std::string(16385, 'x')));  // longer than the bound given to open()
}

TEST_CASE("event_seq reads the seq field, and the listener reports each gap once") {
  CHECK(tools::event_seq("{\"type\":\"frame\",\"seq\":42,\"t\":1}") == 42u);
  CHECK_FALSE(tools::event_seq("{\"type\":\"frame\"}").has_value());
  CHECK_FALSE(tools::event_seq("{\"seq\":-1}").has_value());
  CHECK_FALSE(tools::event_seq("{\"seq\":99999999999999999999999}").has_value());
  tools::EventListener l;
  CHECK_FALSE(l.follow("{\"seq\":0}").has_value());
  CHECK_FALSE(l.follow("{\"seq\":1}").has_value());
  const auto gap = l.follow("{\"seq\":4}");
  REQUIRE(gap.has_value());
  CHECK(gap->expected == 2);
  CHECK(gap->got == 4);
  CHECK(l.lost() == 2);
  CHECK_FALSE(l.follow("{\"seq\":5}").has_value());
}

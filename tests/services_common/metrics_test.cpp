// MetricsEndpoint: off by default, serves GET /metrics on the loopback when given a port,
// refuses a taken port and a bad address with a message naming the option.
#include "fdi/services/metrics.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <prometheus/counter.h>
#include <prometheus/registry.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

/// A TCP socket listening on 127.0.0.1 at a free port (closed on destruction).
class Listener {
 public:
  Listener() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    EXPECT_EQ(listen(fd_, 1), 0);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~Listener() { Close(); }
  void Close() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

std::string ThrownMessage(const MetricsOptions& o) {
  try {
    MetricsEndpoint e(o);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(MetricsEndpoint, OffByDefault) {
  MetricsEndpoint e{MetricsOptions()};
  EXPECT_FALSE(e.serving());
  EXPECT_EQ(e.url(), "");
  // The registry counts all the same.
  prometheus::BuildCounter().Name("x_total").Help("x").Register(e.registry()).Add({}).Increment();
  EXPECT_NE(SerializeMetrics(e.registry()).find("x_total 1"), std::string::npos);
}

TEST(MetricsEndpoint, ServesTheRegistryOnLoopback) {
  Listener free_port;
  const int port = free_port.port();
  free_port.Close();
  MetricsOptions o;
  o.port = port;
  MetricsEndpoint e(o);
  ASSERT_TRUE(e.serving());
  EXPECT_EQ(e.url(), "http://127.0.0.1:" + std::to_string(port) + "/metrics");
  prometheus::BuildCounter()
      .Name("fdi_test_things_total")
      .Help("things")
      .Register(e.registry())
      .Add({{"vehicle", "2"}})
      .Increment(3);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(5, 0);
  const auto res = c.Get("/metrics");
  ASSERT_TRUE(res) << "no answer from " << e.url();
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->body.find("fdi_test_things_total{vehicle=\"2\"} 3"), std::string::npos)
      << res->body;
}

TEST(MetricsEndpoint, RefusesATakenPortAndABadAddress) {
  Listener taken;
  MetricsOptions o;
  o.port = taken.port();
  const std::string taken_message = ThrownMessage(o);
  EXPECT_NE(taken_message.find("--metrics-port " + std::to_string(taken.port())), std::string::npos)
      << taken_message;
  EXPECT_NE(taken_message.find("taken"), std::string::npos) << taken_message;
  o.address = "localhost:9";
  EXPECT_NE(ThrownMessage(o).find("--metrics-address 'localhost:9'"), std::string::npos);
  o.address = "127.0.0.1";
  o.port = 70000;
  EXPECT_NE(ThrownMessage(o).find("expected 1..65535"), std::string::npos);
}

TEST(MetricsEndpoint, TheCommandLineRefusesAPortOutOfRange) {
  for (const char* bad : {"70000", "-1", "http"}) {
    CLI::App app;
    MetricsOptions o;
    AddMetricsOptions(app, &o);
    const char* argv[] = {"service", "--metrics-port", bad};
    EXPECT_THROW(app.parse(3, const_cast<char**>(argv)), CLI::ParseError) << bad;
  }
}

}  // namespace
}  // namespace fdi::services

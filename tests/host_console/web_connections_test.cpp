// The web console's connection layer (services/host_console/web_connections.hpp) alone, with a
// router of two routes: the per-address quota, the growing pool, the end of a connection whose
// answer says `Connection: close`, and the deadlines that keep idle and slow clients from
// holding a worker (a request must arrive whole within request_timeout).
#include "web_connections.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "raw_connection.hpp"

namespace fdi::services {
namespace {

using raw_tcp::ClosedWithin;
using raw_tcp::Connect;

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Sends `request` on a connection of its own and reads the answer until the server closes.
std::string Exchange(int port, const std::string& request) {
  const int fd = Connect(port);
  if (fd < 0) return "";
  timeval tv{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) got.append(buf, std::size_t(n));
  ::close(fd);
  return got;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// GET /ok answers "ok"; GET /close and POST /close answer "bye" with `Connection: close`.
class Router : public ::testing::Test {
 protected:
  void SetUp() override {
    router_.Get("/ok", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("ok", "text/plain");
    });
    const auto bye = [](const httplib::Request&, httplib::Response& res) {
      res.set_header("Connection", "close");
      res.set_content("bye", "text/plain");
    };
    router_.Get("/close", bye);
    router_.Post("/close", bye);
  }
  std::unique_ptr<WebConnections> Listen(const WebLimits& limits, std::size_t workers = 16) {
    return std::make_unique<WebConnections>("127.0.0.1", 0, limits, workers, nullptr, &router_);
  }
  HttpRouter router_;
};

const std::string kOk = "GET /ok HTTP/1.1\r\nHost: x\r\n\r\n";

TEST_F(Router, RequestsAreKeptAliveUpToTheLimit) {
  EXPECT_EQ(Count(ServeBytes(router_, kOk + kOk + kOk, "127.0.0.1", 80, 100), "HTTP/1.1 200"), 3u);
  const std::string two = ServeBytes(router_, kOk + kOk + kOk, "127.0.0.1", 80, 2);
  EXPECT_EQ(Count(two, "HTTP/1.1 200"), 2u) << two;
  EXPECT_NE(two.find("Connection: close"), std::string::npos) << "the last says so";
}

// httplib writes a handler's `Connection: close` but would read on: the layer ends the
// connection, so what follows (a refused request's body) is never taken for a request.
TEST_F(Router, AnAnswerSayingConnectionCloseEndsTheConnection) {
  const std::string get_close = "GET /close HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string answer = ServeBytes(router_, get_close + kOk, "127.0.0.1", 80, 100);
  EXPECT_EQ(Count(answer, "HTTP/1.1 200"), 1u) << answer;
  EXPECT_NE(answer.find("bye"), std::string::npos);
  // After a 100 Continue, the answer's own head is the one read.
  const std::string post_close =
      "POST /close HTTP/1.1\r\nHost: x\r\nExpect: 100-continue\r\nContent-Length: 2\r\n\r\n{}";
  const std::string continued = ServeBytes(router_, post_close + kOk, "127.0.0.1", 80, 100);
  EXPECT_EQ(Count(continued, "HTTP/1.1 100"), 1u) << continued;
  EXPECT_EQ(Count(continued, "HTTP/1.1 200"), 1u) << continued;
  EXPECT_EQ(continued.find("\r\n\r\nok"), std::string::npos) << continued;
  // Over a socket too: the server closes after "bye".
  auto connections = Listen(WebLimits{});
  const std::string over_tcp = Exchange(connections->port(), get_close + kOk);
  EXPECT_EQ(Count(over_tcp, "HTTP/1.1 200"), 1u) << over_tcp;
}

TEST(AddressQuota, EachAddressHoldsAtMostItsPlacesButLoopbackIsNotCounted) {
  AddressQuota quota(2);
  EXPECT_TRUE(quota.Take("192.0.2.1"));
  EXPECT_TRUE(quota.Take("192.0.2.1"));
  EXPECT_FALSE(quota.Take("192.0.2.1"));
  EXPECT_EQ(quota.Held("192.0.2.1"), 2);
  EXPECT_TRUE(quota.Take("192.0.2.2")) << "another address has its own places";
  quota.Give("192.0.2.1");
  EXPECT_TRUE(quota.Take("192.0.2.1")) << "a place given back is taken again";
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(quota.Take("127.0.0.1"));
    EXPECT_TRUE(quota.Take("::1"));
  }
  EXPECT_EQ(quota.Held("127.0.0.1"), 0);
  AddressQuota unlimited(0);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(unlimited.Take("192.0.2.1"));
}

TEST(GrowingThreadPool, MakesThreadsAsJobsNeedThemUpToItsMax) {
  GrowingThreadPool pool(3);
  EXPECT_EQ(pool.threads(), 0u);
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::atomic<int> running{0}, most{0}, done{0};
  const auto job = [&] {
    const int now = ++running;
    for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
    }
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return release; });
    --running;
    ++done;
  };
  pool.Enqueue(job);
  while (running < 1) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(pool.threads(), 1u) << "one job, one thread";
  for (int i = 0; i < 5; ++i) pool.Enqueue(job);
  while (running < 3) std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(pool.threads(), 3u);
  EXPECT_EQ(running, 3) << "the others wait in turn";
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  pool.Shutdown();
  EXPECT_EQ(done, 6) << "every job queued ran";
  EXPECT_EQ(most, 3);
}

TEST_F(Router, AnIdleConnectionIsClosedAtTheRequestTimeout) {
  WebLimits limits;
  limits.request_timeout = 300ms;
  auto connections = Listen(limits);
  const int fd = Connect(connections->port());
  ASSERT_GE(fd, 0);
  const auto start = Clock::now();
  EXPECT_TRUE(ClosedWithin(fd, 2s));
  const auto took = Clock::now() - start;
  EXPECT_GE(took, 250ms);
  EXPECT_LT(took, 1s);
  ::close(fd);
}

// A request sent a byte every 50 ms is cut at request_timeout, however it trickles in, while
// other clients are answered at once beside it.
TEST_F(Router, ATricklingRequestIsCutAtItsDeadlineAndOthersAreServed) {
  WebLimits limits;
  limits.request_timeout = 500ms;
  auto connections = Listen(limits, 4);
  std::vector<int> slow;
  for (int i = 0; i < 4; ++i) {  // as many as the workers
    slow.push_back(Connect(connections->port()));
    ASSERT_GE(slow.back(), 0);
  }
  const std::string request = "GET /ok HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(100, 'x');
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    for (std::size_t k = 0; k < request.size() && !stop; ++k) {
      for (int fd : slow) ::send(fd, &request[k], 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(50ms);
    }
  });
  const auto start = Clock::now();
  for (int fd : slow) EXPECT_TRUE(ClosedWithin(fd, 2s)) << "a trickling request was read on";
  EXPECT_LT(Clock::now() - start, 1500ms);
  const auto asked = Clock::now();
  const std::string answer =
      Exchange(connections->port(), "GET /ok HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_LT(Clock::now() - asked, 200ms);
  EXPECT_NE(answer.find("HTTP/1.1 200"), std::string::npos) << answer;
  stop = true;
  trickle.join();
  for (int fd : slow) ::close(fd);
}

// A connection waits for its request without a worker: two workers serve a client at once
// beside forty idle and twenty trickling connections, and pipelined requests are all
// answered.
TEST_F(Router, IdleAndSlowClientsHoldNoWorker) {
  auto connections = Listen(WebLimits{}, 2);
  std::vector<int> idle, slow;
  for (int i = 0; i < 40; ++i) idle.push_back(Connect(connections->port()));
  for (int i = 0; i < 20; ++i) slow.push_back(Connect(connections->port()));
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    const std::string request = "GET /ok HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(100, 'x');
    for (std::size_t k = 0; k < request.size() && !stop; ++k) {
      for (int fd : slow) ::send(fd, &request[k], 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(20ms);
    }
  });
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(connections->waiting(), 60u);
  for (int i = 0; i < 5; ++i) {
    const auto asked = Clock::now();
    const std::string answer =
        Exchange(connections->port(),
                 kOk + kOk + "GET /ok HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const auto took = Clock::now() - asked;
    EXPECT_EQ(Count(answer, "HTTP/1.1 200"), 3u) << answer;
    EXPECT_LT(took, 200ms);
  }
  stop = true;
  trickle.join();
  for (int fd : idle) ::close(fd);
  for (int fd : slow) ::close(fd);
}

TEST_F(Router, OneClientAddressHoldsAtMostItsConnections) {
  WebLimits limits;
  limits.connections_per_address = 2;
  auto connections = Listen(limits);
  std::vector<int> held;
  for (int i = 0; i < 2; ++i) {
    const int fd = Connect(connections->port(), "127.0.0.2");
    if (fd < 0) GTEST_SKIP() << "cannot connect from 127.0.0.2 here";
    held.push_back(fd);
  }
  std::this_thread::sleep_for(100ms);
  const int third = Connect(connections->port(), "127.0.0.2");
  ASSERT_GE(third, 0);
  EXPECT_TRUE(ClosedWithin(third, 1s)) << "a third connection from 127.0.0.2 was kept";
  ::close(third);
  for (int fd : held) EXPECT_FALSE(ClosedWithin(fd, 10ms));
  for (int fd : held) ::close(fd);
}

TEST_F(Router, StopEndsOpenConnectionsPromptly) {
  auto connections = Listen(WebLimits{});
  std::vector<int> idle;
  for (int i = 0; i < 10; ++i) idle.push_back(Connect(connections->port()));
  std::this_thread::sleep_for(100ms);
  const auto start = Clock::now();
  connections->Stop();
  EXPECT_LT(Clock::now() - start, 500ms) << "idle connections held the stop";
  for (int fd : idle) {
    EXPECT_TRUE(ClosedWithin(fd, 100ms));
    ::close(fd);
  }
  connections->Stop();  // again: nothing more
}

TEST_F(Router, ABusyPortIsAListenErrorSayingWhy) {
  auto first = Listen(WebLimits{});
  try {
    WebConnections second("127.0.0.1", first->port(), WebLimits{}, 1, nullptr, &router_);
    FAIL() << "a second listener bound the same port";
  } catch (const ListenError& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi::services

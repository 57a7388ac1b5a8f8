// netlab_probe: measures what the lab's impairments do to plain UDP (deploy/netlab.sh), so
// that the loss and delay a test sets can be checked against what packets see. `send` writes
// COUNT numbered datagrams at RATE per second, each stamped with CLOCK_MONOTONIC (the same
// clock in every network namespace of one machine); `receive` counts them until COUNT arrived
// or the timeout, and prints one line:
//   received R of C, lost L (X %), one-way p50 P ms, p99 Q ms, throughput T kbit/s, bursts K,
//   mean burst M packets (D ms)
// (T: the UDP payload bytes received × 8 over the time from the first to the last arrival;
// `send --size B` pads each datagram to B bytes, to load a bandwidth cap. A burst is a run of
// consecutive sequence numbers lost; its duration is its datagrams × the sending period around
// it, from the send stamps of the datagrams received on either side: what a Gilbert–Elliott
// loss of the lab, deploy/netlab.sh impair --burst/--burst-packets/--ge, is checked against).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/exit_status.hpp"

namespace {

struct Datagram {
  std::uint64_t seq;
  std::int64_t sent_ns;
};

struct LossRuns {
  int bursts = 0;
  double mean_packets = 0;
  double mean_ms = 0;
};

// The runs of lost datagrams: `sent_ns[k]` is datagram k's send stamp, < 0 if it was lost.
LossRuns RunsOfLoss(const std::vector<std::int64_t>& sent_ns) {
  const int count = static_cast<int>(sent_ns.size());
  int first = -1, last = -1;
  for (int k = 0; k < count; ++k) {
    if (sent_ns[k] < 0) continue;
    if (first < 0) first = k;
    last = k;
  }
  // The mean period, for a run with no datagram received on one side.
  const double mean_period_ns =
      last > first ? static_cast<double>(sent_ns[last] - sent_ns[first]) / (last - first) : 0.0;
  LossRuns runs;
  long long lost = 0;
  double total_ns = 0;
  for (int k = 0; k < count;) {
    if (sent_ns[k] >= 0) {
      ++k;
      continue;
    }
    const int begin = k;
    while (k < count && sent_ns[k] < 0) ++k;
    const int n = k - begin, before = begin - 1, after = k;
    const double period_ns =
        before >= 0 && after < count
            ? static_cast<double>(sent_ns[after] - sent_ns[before]) / (after - before)
            : mean_period_ns;
    ++runs.bursts;
    lost += n;
    total_ns += n * period_ns;
  }
  if (runs.bursts > 0) {
    runs.mean_packets = static_cast<double>(lost) / runs.bursts;
    runs.mean_ms = 1e-6 * total_ns / runs.bursts;
  }
  return runs;
}

std::int64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

class Socket {
 public:
  Socket() : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  }
  ~Socket() { close(fd_); }
  int fd() const { return fd_; }

 private:
  int fd_;
};

sockaddr_in Address(const std::string& ip, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, ip.c_str(), &a.sin_addr) != 1) {
    throw fdi::InvalidArgument("not an IPv4 address: '" + ip + "'");
  }
  return a;
}

constexpr int kMaxSize = 65000;

int Send(const std::string& to, int port, int count, double rate_hz, int size) {
  Socket s;
  const sockaddr_in a = Address(to, port);
  std::vector<char> buffer(static_cast<std::size_t>(std::max<int>(size, sizeof(Datagram))), 0);
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < count; ++k) {
    std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                              period * static_cast<double>(k)));
    const Datagram d{static_cast<std::uint64_t>(k), NowNs()};
    std::memcpy(buffer.data(), &d, sizeof d);
    if (sendto(s.fd(), buffer.data(), buffer.size(), 0, reinterpret_cast<const sockaddr*>(&a),
               sizeof a) < 0) {
      throw std::runtime_error(std::string("sendto: ") + std::strerror(errno));
    }
  }
  std::printf("sent %d datagrams of %zu bytes to %s:%d at %.0f/s\n", count, buffer.size(),
              to.c_str(), port, rate_hz);
  return fdi::kExitOk;
}

int Receive(int port, int count, double timeout_s) {
  Socket s;
  const sockaddr_in a = Address("0.0.0.0", port);
  if (bind(s.fd(), reinterpret_cast<const sockaddr*>(&a), sizeof a) < 0) {
    throw std::runtime_error("bind to port " + std::to_string(port) + ": " + std::strerror(errno));
  }
  timeval tv{0, 100000};
  setsockopt(s.fd(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::vector<std::int64_t> sent_ns(static_cast<std::size_t>(count), -1);  // -1: not (yet) seen
  std::vector<double> delay_ms;
  int received = 0;
  std::int64_t bytes = 0, first_ns = 0, last_ns = 0;
  std::vector<char> buffer(kMaxSize);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  // Ready: the sender may start now.
  std::printf("listening on port %d\n", port);
  std::fflush(stdout);
  while (received < count && std::chrono::steady_clock::now() < deadline) {
    const ssize_t n = recv(s.fd(), buffer.data(), buffer.size(), 0);
    if (n < static_cast<ssize_t>(sizeof(Datagram))) continue;
    Datagram d{};
    std::memcpy(&d, buffer.data(), sizeof d);
    if (d.seq >= static_cast<std::uint64_t>(count) || sent_ns[d.seq] >= 0 || d.sent_ns < 0) {
      continue;
    }
    sent_ns[d.seq] = d.sent_ns;
    ++received;
    const std::int64_t now = NowNs();
    if (received == 1) first_ns = now;
    last_ns = now;
    bytes += n;
    delay_ms.push_back(1e-6 * static_cast<double>(now - d.sent_ns));
  }
  std::sort(delay_ms.begin(), delay_ms.end());
  auto q = [&](double p) {
    return delay_ms.empty() ? 0.0
                            : delay_ms[std::min(delay_ms.size() - 1,
                                                static_cast<std::size_t>(p * delay_ms.size()))];
  };
  const int lost = count - received;
  // The first datagram's bytes arrived before the window starts.
  const double window_s = 1e-9 * static_cast<double>(last_ns - first_ns);
  const double kbit_s =
      window_s > 0.0 ? 8e-3 * static_cast<double>(bytes - bytes / received) / window_s : 0.0;
  const LossRuns runs = RunsOfLoss(sent_ns);
  std::printf(
      "received %d of %d, lost %d (%.2f %%), one-way p50 %.3f ms, p99 %.3f ms, throughput %.0f "
      "kbit/s, bursts %d, mean burst %.2f packets (%.2f ms)\n",
      received, count, lost, 100.0 * lost / count, q(0.5), q(0.99), kbit_s, runs.bursts,
      runs.mean_packets, runs.mean_ms);
  return fdi::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"netlab_probe: loss and one-way delay of UDP through the lab (deploy/netlab.sh)"};
  app.require_subcommand(1);
  std::string to;
  int port = 47000, count = 2000;
  int size = static_cast<int>(sizeof(Datagram));
  double rate_hz = 500.0, timeout_s = 30.0;
  CLI::App* send = app.add_subcommand("send", "send COUNT numbered datagrams");
  send->add_option("--to", to, "receiver's IPv4 address")->required();
  send->add_option("--port", port, "UDP port (default 47000)")->check(CLI::Range(1, 65535));
  send->add_option("--count", count, "datagrams (default 2000)")->check(CLI::Range(1, 10000000));
  send->add_option("--rate", rate_hz, "per second (default 500)")
      ->check(fdi::cli::FiniteRange(1.0, 1e6));
  send->add_option("--size", size, "bytes per datagram (default 16, at most 65000)")
      ->check(CLI::Range(static_cast<int>(sizeof(Datagram)), kMaxSize));
  CLI::App* receive = app.add_subcommand("receive", "count what arrives, print loss and delay");
  receive->add_option("--port", port, "UDP port (default 47000)")->check(CLI::Range(1, 65535));
  receive->add_option("--count", count, "datagrams expected (default 2000)")
      ->check(CLI::Range(1, 10000000));
  receive->add_option("--timeout", timeout_s, "give up after [s] (default 30)")
      ->check(fdi::cli::PositiveSeconds());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  return fdi::RunReportingErrors(
      [&] {
        return *send ? Send(to, port, count, rate_hz, size) : Receive(port, count, timeout_s);
      },
      [](const std::string& m) { std::fprintf(stderr, "netlab_probe: %s\n", m.c_str()); });
}

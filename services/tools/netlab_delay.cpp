// netlab_delay: the lab's delay stage (deploy/netlab.sh impair HOST --delay MS [--jitter MS]).
// This kernel has no netem, so packets are delayed in user space: an iptables NFQUEUE rule on a
// host's INPUT hands each packet to this program, which holds it for delay ± jitter ms (uniform)
// and then accepts it (libnetfilter-queue; the rule's --queue-bypass lets packets through when
// no program listens). Runs until SIGINT/SIGTERM; one line on start, one on stop.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <queue>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/exit_status.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct Held {
  Clock::time_point release;
  std::uint32_t id;
  bool operator>(const Held& o) const { return release > o.release; }
};

struct Stage {
  nfq_q_handle* queue = nullptr;
  std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> jitter;
  double delay_ms = 0.0;
  std::uint64_t packets = 0;
};

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto* s = static_cast<Stage*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (ph == nullptr) return 0;
  const double ms = std::max(0.0, s->delay_ms + s->jitter(s->rng));
  s->held.push({Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double, std::milli>(ms)),
                ntohl(ph->packet_id)});
  ++s->packets;
  return 0;
}

int Run(int queue_num, double delay_ms, double jitter_ms, std::uint64_t seed) {
  if (!(delay_ms >= 0.0) || !(jitter_ms >= 0.0)) {
    throw fdi::InvalidArgument("--delay and --jitter must be ≥ 0");
  }
  Stage s;
  s.delay_ms = delay_ms;
  s.rng.seed(seed);
  s.jitter = std::uniform_real_distribution<double>(-jitter_ms, jitter_ms);
  nfq_handle* h = nfq_open();
  if (h == nullptr) throw std::runtime_error("nfq_open failed (needs root: CAP_NET_ADMIN)");
  nfq_unbind_pf(h, AF_INET);
  if (nfq_bind_pf(h, AF_INET) < 0) throw std::runtime_error("nfq_bind_pf failed");
  s.queue = nfq_create_queue(h, static_cast<std::uint16_t>(queue_num), &OnPacket, &s);
  if (s.queue == nullptr) {
    nfq_close(h);
    throw std::runtime_error("cannot bind NFQUEUE " + std::to_string(queue_num) +
                             " (another program holds it?)");
  }
  nfq_set_mode(s.queue, NFQNL_COPY_META, 0);  // the verdict needs the id only
  nfq_set_queue_maxlen(s.queue, 65536);
  const int fd = nfq_fd(h);
  std::vector<char> buf(1 << 16);
  std::printf("netlab_delay: queue %d, delay %.3f ms ± %.3f ms\n", queue_num, delay_ms, jitter_ms);
  std::fflush(stdout);
  while (!g_stop.load()) {
    // Release what is due, then sleep until the next release or the next packet.
    const auto now = Clock::now();
    while (!s.held.empty() && s.held.top().release <= now) {
      nfq_set_verdict(s.queue, s.held.top().id, NF_ACCEPT, 0, nullptr);
      s.held.pop();
    }
    int timeout_ms = 100;
    if (!s.held.empty()) {
      const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(s.held.top().release -
                                                                              Clock::now());
      timeout_ms = static_cast<int>(std::max<std::int64_t>(0, (wait.count() + 999) / 1000));
      if (wait.count() < 1000) timeout_ms = 0;
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, timeout_ms);
    if (ready > 0 && (p.revents & POLLIN)) {
      const ssize_t n = recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n > 0) nfq_handle_packet(h, buf.data(), static_cast<int>(n));
    } else if (!s.held.empty() && timeout_ms == 0) {
      // Sub-millisecond wait: spin briefly rather than oversleep by a millisecond.
      std::this_thread::yield();
    }
  }
  while (!s.held.empty()) {  // let what is held through
    nfq_set_verdict(s.queue, s.held.top().id, NF_ACCEPT, 0, nullptr);
    s.held.pop();
  }
  nfq_destroy_queue(s.queue);
  nfq_close(h);
  std::printf("netlab_delay: stopped after %llu packets\n",
              static_cast<unsigned long long>(s.packets));
  return fdi::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"netlab_delay: holds each packet of an NFQUEUE for delay ± jitter ms"};
  int queue_num = 0;
  double delay_ms = 0.0, jitter_ms = 0.0;
  std::uint64_t seed = 1;
  app.add_option("--queue", queue_num, "NFQUEUE number")->required()->check(CLI::Range(0, 65535));
  app.add_option("--delay", delay_ms, "mean delay [ms], at most 1e6")
      ->required()
      ->check(fdi::cli::FiniteRange(0.0, 1e6));
  app.add_option("--jitter", jitter_ms, "± uniform jitter [ms] (default 0), at most 1e6")
      ->check(fdi::cli::FiniteRange(0.0, 1e6));
  app.add_option("--seed", seed, "seed of the jitter (default 1)")->check(fdi::cli::SeedValue());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return fdi::RunReportingErrors(
      [&] { return Run(queue_num, delay_ms, jitter_ms, seed); },
      [](const std::string& m) { std::fprintf(stderr, "netlab_delay: %s\n", m.c_str()); });
}

// netlab_delay: the lab's channel stage (deploy/netlab.sh impair HOST --delay MS [--jitter MS],
// --burst MS / --burst-packets N / --ge P,R; deploy/netlab.sh radio). This kernel has no netem,
// so packets are delayed (and lost in bursts) in user space: an iptables NFQUEUE rule on a
// host's INPUT hands each packet to this program, which first asks its loss model, if it has
// one, whether the packet is lost (a Gilbert–Elliott channel, deploy/tools/gilbert_elliott.hpp,
// or a vehicle's radio link at its distance to the roadside unit, deploy/tools/radio_stage.hpp:
// then it is dropped at once), then holds it for delay ± jitter ms (uniform; plus the radio's
// retries) and accepts it (libnetfilter-queue; the rule's
// --queue-bypass lets packets through when no program listens). Loss and delay are one program
// because an accepted verdict leaves the iptables chain: a second NFQUEUE stage after it would
// never see the packet. Runs until SIGINT/SIGTERM; one line on start, one on stop (with the
// packets dropped and their bursts). --check only checks the options and prints the settings.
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
#include <memory>
#include <optional>
#include <queue>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fdi/cli/option_checks.hpp"
#include "fdi/common/exit_status.hpp"
#include "fdi/scenario/scenario.hpp"
#include "gilbert_elliott.hpp"
#include "motorway_radio.hpp"
#include "radio_stage.hpp"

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
  std::optional<fdi::lab::GilbertElliott> loss;
  std::unique_ptr<fdi::lab::RadioStage> radio;
  std::uint64_t packets = 0;
};

double SecondsNow() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto* s = static_cast<Stage*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (ph == nullptr) return 0;
  ++s->packets;
  if (s->loss && s->loss->Lose(SecondsNow())) {
    nfq_set_verdict(s->queue, ntohl(ph->packet_id), NF_DROP, 0, nullptr);
    return 0;
  }
  double radio_ms = 0.0;
  if (s->radio) {
    // The radio copies the IPv4 header's first 4 bytes: the datagram's total length.
    unsigned char* head = nullptr;
    const int copied = nfq_get_payload(nfa, &head);
    const int bytes = copied >= 4 ? (head[2] << 8 | head[3]) : 0;
    const fdi::lab::RadioLink::Verdict v = s->radio->Packet(SecondsNow(), bytes);
    if (v.lost) {
      nfq_set_verdict(s->queue, ntohl(ph->packet_id), NF_DROP, 0, nullptr);
      return 0;
    }
    radio_ms = 1e3 * v.delay_s;
  }
  const double ms = std::max(0.0, s->delay_ms + s->jitter(s->rng)) + radio_ms;
  s->held.push({Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double, std::milli>(ms)),
                ntohl(ph->packet_id)});
  return 0;
}

// The loss model's options (--loss-model ge and its parameterisation, --loss-model radio and
// its scenario or motorway).
struct LossOptions {
  std::string model = "none";
  std::optional<double> loss_pct, burst_ms, burst_packets, ge_p, ge_r, ge_bad_loss, ge_good_loss;
  std::optional<std::string> radio_scenario, position_file, trace;
  std::optional<std::string> motorway, rsu;
  std::optional<int> platoon, vehicle;
};

// A link's radio: the preset set up from a scenario's radio section or a motorway's RSU, where
// the RSU stands, the road's shadowing seed, where the vehicle is put, and its description.
struct Radio {
  fdi::lab::RadioParams params;
  double rsu_x_m = 0, rsu_y_m = 0;
  std::uint64_t seed = 0;  ///< The road's shadowing.
  fdi::lab::RadioStage::Placement place;
  std::string description;
};

std::string Describe(const fdi::scenario::RadioSetting& setting,
                     const fdi::lab::RadioParams& params) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "radio %s, RSU at (%.1f, %.1f) m, P_tx %.1f dBm, 50 %% frame loss at %.1f m, "
                "shadowing %.1f dB",
                params.name.c_str(), setting.rsu_x_m, setting.rsu_y_m, params.tx_power_dbm,
                fdi::lab::RangeOf(params), params.shadowing_db);
  return buffer;
}

// The radio of a scenario's `radio` section (the seed: the section's, else the scenario's), or
// none if it has none.
std::optional<Radio> RadioOfScenario(const std::string& path) {
  const fdi::scenario::Scenario sc = fdi::scenario::LoadScenarioFile(path);
  if (!sc.radio) return std::nullopt;
  Radio r;
  r.params = fdi::lab::RadioOf(*sc.radio);
  r.rsu_x_m = sc.radio->rsu_x_m;
  r.rsu_y_m = sc.radio->rsu_y_m;
  r.seed = sc.radio->seed.value_or(sc.sim.seed);
  r.description = Describe(*sc.radio, r.params);
  return r;
}

// The radio between RSU `rsu` of a motorway file and vehicle `vehicle` of its platoon `platoon`.
Radio RadioOfMotorway(const std::string& path, const std::string& rsu, int platoon, int vehicle) {
  const fdi::motorway::Motorway road = fdi::motorway::LoadMotorway(path);
  fdi::motorway::MotorwayRadio m = fdi::motorway::MotorwayRadioOf(road, rsu, platoon, vehicle);
  Radio r;
  r.params = m.params;
  r.rsu_x_m = m.setting.rsu_x_m;
  r.rsu_y_m = m.setting.rsu_y_m;
  r.seed = m.shadowing_seed;
  r.place = std::move(m.place);
  r.description = fdi::motorway::Describe(m, rsu) + ", platoon " + std::to_string(platoon) +
                  " vehicle " + std::to_string(vehicle);
  return r;
}

// The radio of --radio-scenario or --motorway, if the loss model is radio; fdi::InvalidArgument
// (or a ScenarioError, a FileError: FILE:LINE) names what is wrong.
std::optional<Radio> RadioModel(const LossOptions& o) {
  const bool of_motorway = o.motorway || o.rsu || o.platoon || o.vehicle;
  const bool any = o.radio_scenario || o.position_file || o.trace || of_motorway;
  if (o.model != "radio") {
    if (any) {
      throw fdi::InvalidArgument(
          "--radio-scenario, --motorway, --position-file and --trace need --loss-model radio");
    }
    return std::nullopt;
  }
  if (o.radio_scenario && of_motorway) {
    throw fdi::InvalidArgument("--loss-model radio takes --radio-scenario or --motorway, not both");
  }
  if (!o.radio_scenario && !of_motorway) {
    throw fdi::InvalidArgument(
        "--loss-model radio needs --radio-scenario FILE or --motorway FILE --rsu NAME --platoon P "
        "--vehicle I");
  }
  if (!o.position_file) throw fdi::InvalidArgument("--loss-model radio needs --position-file FILE");
  if (of_motorway) {
    if (!o.motorway || !o.rsu || !o.platoon || !o.vehicle) {
      throw fdi::InvalidArgument(
          "--motorway FILE goes with --rsu NAME, --platoon P and --vehicle I");
    }
    return RadioOfMotorway(*o.motorway, *o.rsu, *o.platoon, *o.vehicle);
  }
  std::optional<Radio> radio = RadioOfScenario(*o.radio_scenario);
  if (!radio) {
    throw fdi::InvalidArgument(*o.radio_scenario + " has no radio section (docs/FORMATS.md)");
  }
  return radio;
}

// The channel of `o`, or none; fdi::InvalidArgument names a bad or missing option.
std::optional<fdi::lab::GilbertElliottParams> LossModel(const LossOptions& o) {
  const bool per_packet = o.ge_p || o.ge_r || o.ge_bad_loss || o.ge_good_loss;
  const bool any = o.loss_pct || o.burst_ms || o.burst_packets || per_packet;
  if (o.model != "ge") {
    if (any) throw fdi::InvalidArgument("the loss options need --loss-model ge");
    return std::nullopt;
  }
  const int ways = (o.burst_ms ? 1 : 0) + (o.burst_packets ? 1 : 0) + (per_packet ? 1 : 0);
  if (ways != 1) {
    throw fdi::InvalidArgument(
        "--loss-model ge takes one of: --loss PCT --burst-ms MS, --loss PCT --burst-packets N, "
        "--ge-p P --ge-r R [--ge-bad-loss PCT] [--ge-good-loss PCT]");
  }
  if (per_packet) {
    if (o.loss_pct) throw fdi::InvalidArgument("--loss goes with --burst-ms or --burst-packets");
    if (!o.ge_p || !o.ge_r) throw fdi::InvalidArgument("--ge-p and --ge-r go together");
    return fdi::lab::PerPacketChain(*o.ge_p, *o.ge_r, o.ge_bad_loss.value_or(100),
                                    o.ge_good_loss.value_or(0));
  }
  if (!o.loss_pct) {
    throw fdi::InvalidArgument(std::string(o.burst_ms ? "--burst-ms" : "--burst-packets") +
                               " needs --loss PCT (the mean loss)");
  }
  if (o.burst_ms) return fdi::lab::BurstSecondsChain(*o.loss_pct, *o.burst_ms / 1e3);
  return fdi::lab::BurstPacketsChain(*o.loss_pct, *o.burst_packets);
}

std::string Settings(int queue_num, double delay_ms, double jitter_ms,
                     const std::optional<fdi::lab::GilbertElliottParams>& loss,
                     const std::optional<Radio>& radio, std::uint64_t seed) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "delay %.3f ms ± %.3f ms", delay_ms, jitter_ms);
  // --check has no queue.
  std::string line = (queue_num >= 0 ? "queue " + std::to_string(queue_num) + ", " : "") + buffer;
  if (loss) {
    line +=
        ", " + fdi::lab::Describe(*loss) + " (Gilbert-Elliott, seed " + std::to_string(seed) + ")";
  }
  if (radio) {
    line += ", " + radio->description + " (shadowing seed " + std::to_string(radio->seed) +
            ", losses seed " + std::to_string(seed) + ")";
  }
  return line;
}

int Run(int queue_num, double delay_ms, double jitter_ms, std::uint64_t seed,
        const LossOptions& loss_options, bool check_only) {
  if (!(delay_ms >= 0.0) || !(jitter_ms >= 0.0)) {
    throw fdi::InvalidArgument("--delay and --jitter must be ≥ 0");
  }
  const std::optional<fdi::lab::GilbertElliottParams> loss = LossModel(loss_options);
  const std::optional<Radio> radio = RadioModel(loss_options);
  if (check_only) {
    std::printf("netlab_delay: %s\n",
                Settings(queue_num, delay_ms, jitter_ms, loss, radio, seed).c_str());
    return fdi::kExitOk;
  }
  if (queue_num < 0) throw fdi::InvalidArgument("--queue is required");
  Stage s;
  s.delay_ms = delay_ms;
  if (loss) {
    s.loss.emplace(*loss, seed);
    // The jitter draws from its own stream (the loss model's is `seed` itself).
    std::seed_seq jitter_seed{seed, std::uint64_t{1}};
    s.rng.seed(jitter_seed);
  } else {
    s.rng.seed(seed);
  }
  s.jitter = std::uniform_real_distribution<double>(-jitter_ms, jitter_ms);
  if (radio) {
    s.radio = std::make_unique<fdi::lab::RadioStage>(
        fdi::lab::RadioLink(radio->params, radio->rsu_x_m, radio->rsu_y_m, radio->seed, seed),
        *loss_options.position_file, loss_options.trace, radio->place);
  }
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
  // The verdict needs the id only; the radio the datagram's length too (the IPv4 header's
  // bytes 2–3).
  if (s.radio) {
    nfq_set_mode(s.queue, NFQNL_COPY_PACKET, 4);
  } else {
    nfq_set_mode(s.queue, NFQNL_COPY_META, 0);
  }
  nfq_set_queue_maxlen(s.queue, 65536);
  const int fd = nfq_fd(h);
  std::vector<char> buf(1 << 16);
  std::printf("netlab_delay: %s\n",
              Settings(queue_num, delay_ms, jitter_ms, loss, radio, seed).c_str());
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
  std::printf("netlab_delay: stopped after %llu packets",
              static_cast<unsigned long long>(s.packets));
  if (s.loss) {
    const fdi::lab::LossCounts& c = s.loss->counts();
    std::printf(", dropped %llu (%.2f %%) in %llu bursts (mean %.2f packets)",
                static_cast<unsigned long long>(c.dropped),
                c.packets > 0 ? 100.0 * static_cast<double>(c.dropped) / c.packets : 0.0,
                static_cast<unsigned long long>(c.bursts),
                c.bursts > 0 ? static_cast<double>(c.dropped) / c.bursts : 0.0);
  }
  if (s.radio) {
    const std::uint64_t d = s.radio->dropped();
    std::printf(", dropped %llu (%.2f %%) by the radio: %s", static_cast<unsigned long long>(d),
                s.packets > 0 ? 100.0 * static_cast<double>(d) / s.packets : 0.0,
                s.radio->Summary().c_str());
  }
  std::printf("\n");
  return fdi::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "netlab_delay: drops the packets of an NFQUEUE its loss model loses, holds the others for "
      "delay ± jitter ms"};
  int queue_num = -1;
  double delay_ms = 0.0, jitter_ms = 0.0;
  std::uint64_t seed = 1;
  bool check_only = false;
  std::optional<std::string> radio_of;
  LossOptions lo;
  app.add_option("--queue", queue_num, "NFQUEUE number (required unless --check)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--delay", delay_ms, "mean delay [ms] (default 0), at most 1e6")
      ->check(fdi::cli::FiniteRange(0.0, 1e6));
  app.add_option("--jitter", jitter_ms, "± uniform jitter [ms] (default 0), at most 1e6")
      ->check(fdi::cli::FiniteRange(0.0, 1e6));
  app.add_option("--seed", seed, "seed of the loss model and the jitter (default 1)")
      ->check(fdi::cli::SeedValue());
  app.add_option("--loss-model", lo.model,
                 "none (default), ge (Gilbert-Elliott) or radio (a vehicle's distance to the RSU)")
      ->check(CLI::IsMember({"none", "ge", "radio"}));
  app.add_option("--loss", lo.loss_pct, "ge: mean loss [%], in (0, 100)");
  app.add_option("--burst-ms", lo.burst_ms, "ge: mean burst (bad state) duration [ms], > 0");
  app.add_option("--burst-packets", lo.burst_packets, "ge: mean burst length [packets], >= 1");
  app.add_option("--ge-p", lo.ge_p, "ge per packet: P(good to bad) [%] (netem's p)");
  app.add_option("--ge-r", lo.ge_r, "ge per packet: P(bad to good) [%] (netem's r), > 0");
  app.add_option("--ge-bad-loss", lo.ge_bad_loss,
                 "ge per packet: loss in the bad state [%] (default 100; netem's 1-h)");
  app.add_option("--ge-good-loss", lo.ge_good_loss,
                 "ge per packet: loss in the good state [%] (default 0; netem's 1-k)");
  app.add_option("--radio-scenario", lo.radio_scenario,
                 "radio: the scenario whose radio section (preset, RSU, range) is the channel");
  app.add_option("--motorway", lo.motorway,
                 "radio: instead of --radio-scenario, the link between an RSU of this motorway "
                 "file and a vehicle on its road (deploy/motorways/*.yaml; with --rsu, --platoon, "
                 "--vehicle)");
  app.add_option("--rsu", lo.rsu, "radio --motorway: the RSU's name");
  app.add_option("--platoon", lo.platoon, "radio --motorway: the vehicle's platoon")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--vehicle", lo.vehicle, "radio --motorway: the vehicle, 0 the leader")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--position-file", lo.position_file,
                 "radio: the vehicle's position, as its agent writes it (--position-file)");
  app.add_option("--trace", lo.trace, "radio: write what the link set and did, every 0.5 s");
  app.add_option("--radio-of", radio_of,
                 "print the radio of this scenario's radio section (or \"none\") and exit");
  app.add_flag("--check", check_only, "check the options, print the settings and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fdi::kExitOk : fdi::kExitBadInput;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return fdi::RunReportingErrors(
      [&] {
        if (radio_of) {
          const std::optional<Radio> radio = RadioOfScenario(*radio_of);
          std::printf("%s\n", radio ? radio->description.c_str() : "none");
          return fdi::kExitOk;
        }
        return Run(queue_num, delay_ms, jitter_ms, seed, lo, check_only);
      },
      [](const std::string& m) { std::fprintf(stderr, "netlab_delay: %s\n", m.c_str()); });
}

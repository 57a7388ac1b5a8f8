// libFuzzer target: the bytes a client sends on one connection to the host console's web
// server (services/host_console/web_server.cpp): request lines, paths and their escapes, query
// strings (GET /api/history's since, until, level, limit), headers (framing, Host, Origin,
// cookies) and bodies (an acknowledgement's {"operator": ...}), several requests per connection.
// They are served by WebServer::ServeBytes, the loop of the server's own connections over bytes
// in memory: httplib's request parsing and routing, then the console's checks and handlers, the
// same as a socket's (no TLS, no login: its scrypt check is slow by design). The server has a
// history of three changes, a board of two alarms and a stand-in for the console's loop that
// answers acknowledgements as HostConsoleApp::DrainWebAcks does. It has no room for event
// streams (max_streams 0): /api/events answers 503 here, as when the streams are all taken,
// since a live stream never ends. The server listens on a free port: ":8080" in an input
// stands for it (Host and Origin are checked against it).
//
// Every answer of the API is the server's own (a 4xx for a bad request); a 500 means that an
// undocumented exception escaped a handler, and is a finding (abort), as are crashes, sanitizer
// reports and hangs.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "web_hub.hpp"
#include "web_json.hpp"
#include "web_server.hpp"

namespace {

using namespace fdi;
using namespace fdi::services;
using namespace std::chrono_literals;

msg::Alarm Change(const std::string& id, msg::AlarmLevel level, bool raised, std::uint64_t seq) {
  msg::Alarm a;
  a.alarm_id(id);
  a.monitor_run("run1");
  a.seq(seq);
  a.level(level);
  a.event(raised ? msg::EVENT_ALARM_RAISED : msg::EVENT_ALARM_CLEARED);
  a.state(raised ? msg::STATE_RAISED : msg::STATE_CLEARED);
  a.spacing(-1);
  a.vehicle(1);
  a.value(std::nan(""));
  a.threshold(std::nan(""));
  a.onset_s(std::nan(""));
  a.t_s(12.5);
  a.message("fuzz alarm " + id);
  return a;
}

struct Console {
  std::string db;
  std::unique_ptr<AlarmStore> store;
  AlarmBoard board;
  std::unique_ptr<WebHub> hub;
  std::unique_ptr<WebServer> server;
  std::thread loop;

  Console() {
    db = "/tmp/fdi_web_fuzz_" + std::to_string(::getpid()) + ".sqlite";
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db + suffix).c_str());
    store = std::make_unique<AlarmStore>(db);
    Insert(Change("p0/system/r1", msg::LEVEL_SYSTEM, true, 1), 1000);
    Insert(Change("p0/component/v1/R1", msg::LEVEL_COMPONENT, true, 1), 2000);
    Insert(Change("p0/component/v1/R1", msg::LEVEL_COMPONENT, false, 2), 3000);
    WebHubOptions o;
    o.db = db;
    o.max_streams = 0;
    hub = std::make_unique<WebHub>(o);
    hub->SetBoard(board);
    WebServerOptions w;
    w.port = 0;
    w.web_root = FDI_WEB_ROOT;
    w.db = db;
    server = std::make_unique<WebServer>(w, hub.get());
    // What HostConsoleApp::DrainWebAcks does, without DDS.
    loop = std::thread([this] {
      for (;;) {
        for (AckRequest& r : hub->TakeAckRequests()) {
          const BoardEntry* e = board.Find(r.alarm_id);
          if (e == nullptr) {
            r.reply.set_value({404, ErrorJson(404, "no alarm " + r.alarm_id + " on the board")});
            continue;
          }
          if (const BoardEntry* changed = board.Acknowledge({r.alarm_id, r.operator_name, 5000}))
            hub->UpdateAlarm(*changed);
          r.reply.set_value({200, AlarmEntryJson(*board.Find(r.alarm_id))});
        }
        std::this_thread::sleep_for(1ms);
      }
    });
    loop.detach();  // the process ends with it
  }
  void Insert(const msg::Alarm& a, std::int64_t ms) {
    board.Apply({*store->Insert(a, ms), a, ms, false});
  }
};

Console* g_console = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_console = new Console();  // never destroyed: its loop runs until the process ends
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // The server's port is a free one, not 8080: ":8080" (in Host, Origin) stands for it, so that
  // an input means the same on every run.
  const std::string port = ":" + std::to_string(g_console->server->port());
  for (std::size_t at = bytes.find(":8080"); at != std::string::npos;
       at = bytes.find(":8080", at + port.size())) {
    bytes.replace(at, 5, port);
  }
  const std::string answer = g_console->server->ServeBytes(bytes, "127.0.0.1");
  // Every answer's status line (each answer: its head, then Content-Length bytes of body); a
  // 500 is an exception no handler expected.
  std::size_t at = 0;
  while (at < answer.size() && answer.compare(at, 9, "HTTP/1.1 ") == 0) {
    if (answer.compare(at + 9, 3, "500") == 0) {
      std::fprintf(stderr, "web_request_fuzzer: a 500 answer:\n%s\n", answer.c_str() + at);
      std::abort();
    }
    const std::size_t head_end = answer.find("\r\n\r\n", at);
    if (head_end == std::string::npos) break;
    const std::size_t length = answer.find("\r\nContent-Length: ", at);
    std::size_t body = 0;
    if (length != std::string::npos && length < head_end) {
      body = std::strtoull(answer.c_str() + length + 18, nullptr, 10);
    }
    at = head_end + 4 + body;
  }
  return 0;
}

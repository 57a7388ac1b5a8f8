// The web console's server in process (services/host_console/web_server.hpp, web_hub.hpp):
// the JSON API and its errors, the event stream (snapshot first, then changes; statuses
// decimated), acknowledgements through the console's loop, history filters, and refusals to
// start. The page itself is tested in a real browser (web_console_test.sh).
#include "web_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "raw_connection.hpp"
#include "web_json.hpp"

namespace fdi::services {
namespace {

using raw_tcp::ClosedWithin;
using raw_tcp::Connect;

using Json = nlohmann::json;
using namespace std::chrono_literals;

std::string TempDb(const std::string& name) {
  std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  return path;
}

msg::Alarm Change(const std::string& id, msg::AlarmLevel level, bool raised, std::uint64_t seq) {
  msg::Alarm a;
  a.alarm_id(id);
  a.platoon_id(static_cast<std::uint32_t>(std::stoul(id.substr(1))));  // p<P>/...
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
  a.message("test alarm " + id);
  return a;
}

// What the server sends on `fd` until it closes the connection (or 5 s pass without a byte).
std::string ReadToEnd(int fd) {
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    got.append(buf, static_cast<std::size_t>(n));
  return got;
}

// Sends `request` as it is on a connection of its own; the answer, whole.
std::string Exchange(int port, const std::string& request) {
  const int fd = Connect(port);
  if (fd < 0) return "";
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string answer = ReadToEnd(fd);
  ::close(fd);
  return answer;
}

int StatusOf(const std::string& answer) {
  return answer.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(answer.c_str() + 9) : 0;
}

std::string BodyOf(const std::string& answer) {
  const auto end = answer.find("\r\n\r\n");
  return end == std::string::npos ? "" : answer.substr(end + 4);
}

msg::FleetStatus Status(double t_s, int vehicles) {
  msg::FleetStatus s;
  s.platoon_id(0);
  s.t_s(t_s);
  s.tick(static_cast<std::int64_t>(t_s * 100));
  s.desired_spacing_m(0.5);
  s.spacing_band_m(0.05);
  for (int j = 0; j + 1 < vehicles; ++j) {
    s.spacing_m().push_back(0.5);
    s.residual_name().push_back("r" + std::to_string(j + 1));
    s.residual().push_back(std::nan(""));
    s.threshold().push_back(0.012);
  }
  s.component_residual_name({"R1", "R2", "R3", "R4", "R5", "R6"});
  s.component_residual_label(
      {"front IR", "wheel/gyro", "right incr.", "left incr.", "GPS", "rear IR"});
  for (int v = 0; v < vehicles; ++v) {
    msg::VehicleStatus x;
    x.vehicle_id(static_cast<std::uint32_t>(v));
    x.state(msg::VEHICLE_OK);
    x.component_ratio({0.1, 0.2, 0.3, 0.4, 0.5, std::nan("")});
    s.vehicles().push_back(x);
  }
  return s;
}

// The server with a store, a hub and a stand-in for the console's loop that answers
// acknowledgements from a board (what HostConsoleApp::DrainWebAcks does, without DDS).
class WebServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = TempDb("web_server");
    store_ = std::make_unique<AlarmStore>(db_);
    Insert(Change("p0/system/r1", msg::LEVEL_SYSTEM, true, 1), 1000);
    Insert(Change("p0/component/v1/R1", msg::LEVEL_COMPONENT, true, 1), 2000);
    Insert(Change("p0/component/v1/R1", msg::LEVEL_COMPONENT, false, 2), 3000);
    WebHubOptions o;
    o.db = db_;
    hub_ = std::make_unique<WebHub>(o);
    hub_->SetBoard(board_);
    WebServerOptions w;
    w.port = 0;
    w.web_root = FDI_WEB_ROOT;
    w.db = db_;
    server_ = std::make_unique<WebServer>(w, hub_.get());
    loop_ = std::thread([this] {
      while (!stop_) {
        for (AckRequest& r : hub_->TakeAckRequests()) {
          const BoardEntry* e = board_.Find(r.alarm_id);
          if (e == nullptr) {
            r.reply.set_value({404, ErrorJson(404, "no alarm " + r.alarm_id + " on the board")});
            continue;
          }
          if (const BoardEntry* changed = board_.Acknowledge({r.alarm_id, r.operator_name, 5000}))
            hub_->UpdateAlarm(*changed);
          r.reply.set_value({200, AlarmEntryJson(*board_.Find(r.alarm_id))});
        }
        std::this_thread::sleep_for(5ms);
      }
    });
  }
  void TearDown() override {
    stop_ = true;
    loop_.join();
    server_.reset();
  }
  void Insert(const msg::Alarm& a, std::int64_t ms) {
    board_.Apply({*store_->Insert(a, ms), a, ms, false});
  }
  httplib::Client Client() {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(5, 0);
    return c;
  }
  // The body of an error answer, checked to be the API's JSON error with that status.
  static std::string ErrorOf(const httplib::Result& r, int status) {
    EXPECT_TRUE(r) << "no answer";
    if (!r) return "";
    EXPECT_EQ(r->status, status) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const Json j = Json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j["error"].is_string() && j["status"] == status) << r->body;
    return j.value("error", "");
  }

  std::string db_;
  std::unique_ptr<AlarmStore> store_;
  AlarmBoard board_;
  std::unique_ptr<WebHub> hub_;
  std::unique_ptr<WebServer> server_;
  std::thread loop_;
  std::atomic<bool> stop_{false};
};

TEST_F(WebServerTest, ServesThePageOnLoopback) {
  EXPECT_EQ(server_->url(), "http://127.0.0.1:" + std::to_string(server_->port()) + "/");
  auto c = Client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("platoon-fdi console"), std::string::npos);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html");
  auto js = c.Get("/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript");
}

// ServeBytes (the fuzzer's way in, tests/fuzz/web_request_fuzzer.cpp) answers as a connection
// does: the same status and body, requests kept alive one after the other, a refused framing
// closing the connection (what follows it is not served).
TEST_F(WebServerTest, ServeBytesAnswersAsAConnectionDoes) {
  const std::string state = "GET /api/state HTTP/1.1\r\n\r\n";
  const std::string over_socket =
      Exchange(server_->port(), "GET /api/state HTTP/1.1\r\nConnection: close\r\n\r\n");
  const std::string in_memory = server_->ServeBytes(state);
  EXPECT_EQ(StatusOf(in_memory), 200);
  EXPECT_EQ(StatusOf(over_socket), 200);
  EXPECT_EQ(Json::parse(BodyOf(in_memory), nullptr, false)["alarms"],
            Json::parse(BodyOf(over_socket), nullptr, false)["alarms"]);

  const std::string two = server_->ServeBytes(state + "GET /index.html%00.js HTTP/1.1\r\n\r\n");
  const auto second = two.find("HTTP/1.1 ", 1);
  ASSERT_NE(second, std::string::npos) << two;
  EXPECT_EQ(StatusOf(two.substr(second)), 400);

  const std::string closed = server_->ServeBytes(
      "POST /api/alarms/p0/system/r1/ack HTTP/1.1\r\nContent-Type: application/json\r\n"
      "Content-Length: abc\r\n\r\n" +
      state);
  EXPECT_EQ(StatusOf(closed), 400);
  EXPECT_EQ(closed.find("HTTP/1.1 ", 1), std::string::npos) << closed;
}

TEST_F(WebServerTest, StateHasTheBoardWithIsaStates) {
  auto r = Client().Get("/api/state");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const Json j = Json::parse(r->body);
  ASSERT_EQ(j["alarms"].size(), 2u);
  for (const Json& a : j["alarms"]) {
    if (a["alarm_id"] == "p0/system/r1") {
      EXPECT_EQ(a["isa_state"], "unacknowledged");
      EXPECT_EQ(a["severity"], "high");
      EXPECT_TRUE(a["value"].is_null());  // NaN on the wire is null
    } else {
      EXPECT_EQ(a["alarm_id"], "p0/component/v1/R1");
      EXPECT_EQ(a["isa_state"], "cleared_unacknowledged");
    }
  }
  EXPECT_TRUE(j["status"].is_null());
  EXPECT_FALSE(j["monitor"]["live"].get<bool>());
}

TEST_F(WebServerTest, AnUndeterminedDiagnosisShowsItsCandidatesOnTheBoardAndInTheHistory) {
  msg::Alarm d = Change("p0/diagnosis/v1/undetermined", msg::LEVEL_SYSTEM, true, 1);
  d.event(msg::EVENT_DIAGNOSIS);
  d.component_name("undetermined");
  d.candidates({"ir_front", "ir_rear", "actuator"});
  Insert(d, 4000);
  hub_->UpdateAlarm(*board_.Find("p0/diagnosis/v1/undetermined"));
  auto c = Client();
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  const Json state = Json::parse(r->body);
  bool seen = false;
  for (const Json& a : state["alarms"]) {
    if (a["alarm_id"] != "p0/diagnosis/v1/undetermined") continue;
    seen = true;
    EXPECT_EQ(a["component"], "undetermined");
    EXPECT_EQ(a["candidates"], Json::array({"ir_front", "ir_rear", "actuator"}));
  }
  EXPECT_TRUE(seen) << r->body;
  r = c.Get("/api/history?limit=1");
  ASSERT_TRUE(r);
  const Json rows = Json::parse(r->body)["rows"];
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["candidates"], Json::array({"ir_front", "ir_rear", "actuator"})) << r->body;
}

TEST_F(WebServerTest, UnknownRoutesAndWrongMethodsAreJsonErrors) {
  auto c = Client();
  EXPECT_NE(ErrorOf(c.Get("/api/nope"), 404).find("/api/nope"), std::string::npos);
  EXPECT_NE(ErrorOf(c.Get("/no/such/page.html"), 404).find("/no/such/page.html"),
            std::string::npos);
  auto r = c.Post("/api/state", "", "application/json");
  EXPECT_NE(ErrorOf(r, 405).find("GET"), std::string::npos);
  EXPECT_EQ(r->get_header_value("Allow"), "GET");
  ErrorOf(c.Get("/api/alarms/p0/system/r1/ack"), 405);
}

TEST_F(WebServerTest, MalformedAlarmIdsAre400) {
  auto c = Client();
  const std::vector<std::string> ids{"bad%20id!",           "p0",
                                     "x0%2Fsystem%2Fr1",    "p0%2F..%2Fetc",
                                     "p0%2Fsystem%2Fr1%00", "p0/" + std::string(250, 'a')};
  for (const std::string& id : ids) {
    auto r = c.Post(("/api/alarms/" + id + "/ack").c_str(), "", "application/json");
    EXPECT_NE(ErrorOf(r, 400).find("malformed alarm id"), std::string::npos) << id;
  }
}

TEST_F(WebServerTest, AcksFromOtherSitesArePrevented) {
  auto c = Client();
  // A form post (no JSON) needs no CORS preflight: refused.
  auto r = c.Post("/api/alarms/p0/system/r1/ack", "operator=x", "text/plain");
  EXPECT_NE(ErrorOf(r, 415).find("application/json"), std::string::npos);
  // A request from another origin's page.
  r = c.Post("/api/alarms/p0/system/r1/ack", {{"Origin", "http://evil.example"}}, "{}",
             "application/json");
  EXPECT_NE(ErrorOf(r, 403).find("evil.example"), std::string::npos);
  // A DNS-rebinding page reaches the loopback under another name.
  r = c.Get("/api/state", {{"Host", "evil.example:" + std::to_string(server_->port())}});
  EXPECT_NE(ErrorOf(r, 403).find("evil.example"), std::string::npos);
  EXPECT_EQ(board_.Find("p0/system/r1")->state(), IsaState::kUnacknowledged);
  // The page's own requests pass.
  const std::string self = "http://127.0.0.1:" + std::to_string(server_->port());
  r = c.Get("/api/state", {{"Origin", self}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(WebServerTest, AnAckForAnAlarmNotOnTheBoardIs404) {
  auto r = Client().Post("/api/alarms/p0%2Fsystem%2Fr99/ack", "", "application/json");
  EXPECT_NE(ErrorOf(r, 404).find("p0/system/r99"), std::string::npos);
}

TEST_F(WebServerTest, BadAckBodiesAre400) {
  auto c = Client();
  ErrorOf(c.Post("/api/alarms/p0/system/r1/ack", "{bad", "application/json"), 400);
  ErrorOf(c.Post("/api/alarms/p0/system/r1/ack", "[1]", "application/json"), 400);
  ErrorOf(c.Post("/api/alarms/p0/system/r1/ack", R"({"operator": 5})", "application/json"), 400);
  ErrorOf(c.Post("/api/alarms/p0/system/r1/ack", Json{{"operator", std::string(65, 'x')}}.dump(),
                 "application/json"),
          400);
  EXPECT_EQ(board_.Find("p0/system/r1")->state(), IsaState::kUnacknowledged);
}

TEST_F(WebServerTest, AcknowledgingChangesTheStateOnceAndTellsTheStreams) {
  httplib::Client events("127.0.0.1", server_->port());
  std::string received;
  std::atomic<bool> got_ack{false};
  std::thread reader([&] {
    events.Get("/api/events", [&](const char* data, std::size_t n) {
      received.append(data, n);
      if (received.find("event: alarm\n") != std::string::npos) got_ack = true;
      return !got_ack;
    });
  });
  while (hub_->open_streams() == 0) std::this_thread::sleep_for(5ms);
  auto c = Client();
  auto r =
      c.Post("/api/alarms/p0%2Fsystem%2Fr1/ack", R"({"operator": "alice"})", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  Json j = Json::parse(r->body);
  EXPECT_EQ(j["isa_state"], "acknowledged");
  EXPECT_EQ(j["ack_operator"], "alice");
  // Again: idempotent, still alice's.
  r = c.Post("/api/alarms/p0/system/r1/ack", R"({"operator": "bob"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(Json::parse(r->body)["ack_operator"], "alice");
  reader.join();
  // The stream began with retry and the snapshot, then told the acknowledgement.
  EXPECT_EQ(received.rfind("retry: 1000\n\nevent: snapshot\ndata: {", 0), 0u) << received;
  const auto alarm = received.find("event: alarm\ndata: ");
  ASSERT_NE(alarm, std::string::npos);
  const auto line_end = received.find('\n', alarm + 13);
  const Json event = Json::parse(received.substr(alarm + 19, line_end - alarm - 19));
  EXPECT_EQ(event["alarm_id"], "p0/system/r1");
  EXPECT_EQ(event["isa_state"], "acknowledged");
}

TEST_F(WebServerTest, StatusesAreDecimatedAndKeptAsTrend) {
  // 100 FleetStatus a second for 2 s of the hub's clock: at 5 Hz, 10 (or 11) are sent on.
  const auto t0 = WebHub::Clock::now();
  for (int k = 0; k < 200; ++k) {
    hub_->UpdateStatus(Status(k * 0.01, 20), 0, t0 + k * 10ms);
  }
  const Json j = Json::parse(Client().Get("/api/state")->body);
  const std::size_t sent = j["trend"].size();
  EXPECT_GE(sent, 10u);
  EXPECT_LE(sent, 11u);
  EXPECT_TRUE(j["monitor"]["live"].get<bool>());
  const Json& s = j["status"];
  EXPECT_EQ(s["vehicles"].size(), 20u);
  EXPECT_EQ(s["residual_names"][0], "r1");
  EXPECT_TRUE(s["residual"][0].is_null());
  EXPECT_TRUE(s["vehicles"][0]["ratio"][5].is_null());
  EXPECT_DOUBLE_EQ(s["desired_spacing_m"].get<double>(), 0.5);
  // Silent for longer than the timeout: the monitor is reported silent.
  hub_->CheckMonitor(t0 + 5s);
  EXPECT_FALSE(Json::parse(Client().Get("/api/state")->body)["monitor"]["live"].get<bool>());
}

msg::FleetStatus StatusOf(std::uint32_t platoon, double t_s, int vehicles) {
  msg::FleetStatus s = Status(t_s, vehicles);
  s.platoon_id(platoon);
  s.monitor_run("run_p" + std::to_string(platoon));
  return s;
}

// A console of no motorway answers null (a page asks every console; a 404 would be an error in
// its log); one started with --motorway, the road it was given.
TEST_F(WebServerTest, TheMotorwayIsNullWithoutOneAndTheRoadWithOne) {
  const auto none = Client().Get("/api/motorway");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 200);
  EXPECT_TRUE(Json::parse(none->body).is_null());
  WebServerOptions w;
  w.port = 0;
  w.web_root = FDI_WEB_ROOT;
  w.db = db_;
  w.road_json = R"({"name":"three_rsus","rsus":[{"name":"rsu_a"}]})";
  WebServer road(w, hub_.get());
  httplib::Client c("127.0.0.1", road.port());
  const auto got = c.Get("/api/motorway");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, 200);
  EXPECT_EQ(Json::parse(got->body)["rsus"][0]["name"], "rsu_a");
}

// One console for a fleet. /api/fleet lists every platoon heard, by status or by
// alarm, each with its monitor's liveness, vehicle states and alarm counts; a platoon's monitor
// that falls silent is silent there, the others live.
TEST_F(WebServerTest, TheFleetListsEveryPlatoonWithItsMonitorStatesAndAlarms) {
  const auto t0 = WebHub::Clock::now();
  msg::FleetStatus p3 = StatusOf(3, 1.0, 4);
  p3.vehicles()[2].state(msg::VEHICLE_ERROR);
  p3.vehicles()[2].component_ratio({0.1, 2.5, 0.3, 0.4, 0.5, 0.2});
  hub_->UpdateStatus(StatusOf(0, 1.0, 5), 0, t0);
  hub_->UpdateStatus(p3, 0, t0);
  // Platoon 7 only has an alarm (its monitor's statuses not heard).
  Insert(Change("p7/communication/v2", msg::LEVEL_COMMUNICATION, true, 1), 4000);
  hub_->SetBoard(board_);
  const Json fleet = Json::parse(Client().Get("/api/fleet")->body);
  EXPECT_EQ(fleet["default_platoon"], 0) << "the first platoon heard";
  ASSERT_EQ(fleet["platoons"].size(), 3u) << fleet.dump();
  const Json& a = fleet["platoons"][0];
  EXPECT_EQ(a["platoon"], 0);
  EXPECT_TRUE(a["monitor"]["live"].get<bool>());
  EXPECT_EQ(a["status"]["vehicles"], 5);
  EXPECT_EQ(a["status"]["states"]["OK"], 5);
  EXPECT_EQ(a["status"]["monitor_run"], "run_p0");
  // SetUp's board: p0/system/r1 raised, p0/component/v1/R1 raised and cleared, none acked.
  EXPECT_EQ(a["alarms"]["active"], 1);
  EXPECT_EQ(a["alarms"]["unacknowledged"], 2);
  EXPECT_EQ(a["alarms"]["worst_severity"], "high");
  const Json& b = fleet["platoons"][1];
  EXPECT_EQ(b["platoon"], 3);
  EXPECT_EQ(b["status"]["states"]["ERROR"], 1);
  EXPECT_EQ(b["status"]["states"]["OK"], 3);
  EXPECT_DOUBLE_EQ(b["status"]["worst_ratio"].get<double>(), 2.5);
  EXPECT_EQ(b["status"]["worst_ratio_vehicle"], 2);
  EXPECT_EQ(b["alarms"]["unacknowledged"], 0);
  EXPECT_TRUE(b["alarms"]["worst_severity"].is_null());
  const Json& c = fleet["platoons"][2];
  EXPECT_EQ(c["platoon"], 7);
  EXPECT_TRUE(c["status"].is_null());
  EXPECT_FALSE(c["monitor"]["live"].get<bool>());
  EXPECT_EQ(c["alarms"]["worst_severity"], "critical");
  // Platoon 3's monitor goes on, platoon 0's falls silent.
  hub_->UpdateStatus(StatusOf(3, 4.0, 4), 0, t0 + 3s);
  hub_->CheckMonitor(t0 + 3s);
  const Json later = Json::parse(Client().Get("/api/fleet")->body);
  EXPECT_FALSE(later["platoons"][0]["monitor"]["live"].get<bool>());
  EXPECT_TRUE(later["platoons"][1]["monitor"]["live"].get<bool>());
  EXPECT_TRUE(
      Json::parse(Client().Get("/api/state?platoon=3")->body)["monitor"]["live"].get<bool>());
  EXPECT_FALSE(Json::parse(Client().Get("/api/state")->body)["monitor"]["live"].get<bool>());
  ErrorOf(Client().Get("/api/fleet?platoon=1"), 400);
}

// Drill-down: /api/state and /api/events of one platoon carry its status and trend only (the
// alarms of every platoon, as before); without `platoon`, the default one.
TEST_F(WebServerTest, StateAndEventsFollowTheAskedPlatoon) {
  const auto t0 = WebHub::Clock::now();
  for (int k = 0; k < 10; ++k) {
    hub_->UpdateStatus(StatusOf(0, k * 0.5, 5), 0, t0 + k * 500ms);
    hub_->UpdateStatus(StatusOf(2, 100 + k * 0.5, 3), 0, t0 + k * 500ms);
  }
  const Json p2 = Json::parse(Client().Get("/api/state?platoon=2")->body);
  EXPECT_EQ(p2["platoon"], 2);
  EXPECT_EQ(p2["status"]["platoon"], 2);
  EXPECT_EQ(p2["status"]["vehicles"].size(), 3u);
  ASSERT_EQ(p2["trend"].size(), 10u);
  for (const Json& point : p2["trend"]) EXPECT_EQ(point["platoon"], 2);
  EXPECT_EQ(p2["alarms"].size(), 2u) << "the alarms of every platoon";
  EXPECT_EQ(p2["fleet"]["platoons"].size(), 2u);
  const Json dflt = Json::parse(Client().Get("/api/state")->body);
  EXPECT_EQ(dflt["platoon"], 0);
  EXPECT_EQ(dflt["status"]["platoon"], 0);
  // A platoon not heard (yet): its page waits for its first status.
  const Json none = Json::parse(Client().Get("/api/state?platoon=9")->body);
  EXPECT_EQ(none["platoon"], 9);
  EXPECT_TRUE(none["status"].is_null());
  EXPECT_TRUE(none["trend"].empty());
  for (const char* bad :
       {"/api/state?platoon=x", "/api/state?platoon=-1", "/api/state?platoon=4294967296",
        "/api/state?platoon=", "/api/state?vehicle=1", "/api/events?platoon=1e3"}) {
    EXPECT_NE(ErrorOf(Client().Get(bad), 400), "") << bad;
  }
  // A stream of platoon 2 gets platoon 2's statuses, never platoon 0's; the fleet summary
  // goes to every stream.
  std::shared_ptr<EventStream> s2 = hub_->OpenStream(2), s0 = hub_->OpenStream();
  ASSERT_TRUE(s2 && s0);
  hub_->UpdateStatus(StatusOf(0, 20.0, 5), 0, t0 + 20s);
  hub_->UpdateStatus(StatusOf(2, 120.0, 3), 0, t0 + 20s);
  auto statuses = [](EventStream& s, int* fleets, int snapshot_platoon) {
    std::vector<int> platoons;
    std::string frame;
    while (s.Wait(&frame, 50ms) == EventStream::Next::kFrame) {
      if (frame.rfind("event: snapshot", 0) == 0) {
        EXPECT_EQ(Json::parse(frame.substr(frame.find("data: ") + 6))["platoon"], snapshot_platoon);
      }
      if (frame.rfind("event: fleet", 0) == 0) ++*fleets;
      if (frame.rfind("event: status", 0) == 0) {
        platoons.push_back(Json::parse(frame.substr(frame.find("data: ") + 6))["platoon"]);
      }
    }
    return platoons;
  };
  int fleets2 = 0, fleets0 = 0;
  EXPECT_EQ(statuses(*s2, &fleets2, 2), std::vector<int>{2});
  EXPECT_EQ(statuses(*s0, &fleets0, 0), std::vector<int>{0});
  EXPECT_EQ(fleets2, 1);
  EXPECT_EQ(fleets0, 1);
}

TEST_F(WebServerTest, HistoryFiltersByTimeLevelAndLimit) {
  auto c = Client();
  auto rows = [&](const std::string& query) {
    auto r = c.Get(("/api/history" + query).c_str());
    EXPECT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    return Json::parse(r->body);
  };
  EXPECT_EQ(rows("")["rows"].size(), 3u);
  Json j = rows("?level=system");
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(j["rows"][0]["alarm_id"], "p0/system/r1");
  EXPECT_EQ(rows("?level=component,system")["rows"].size(), 3u);
  EXPECT_EQ(rows("?since=2&until=2.5")["rows"].size(), 1u);  // Unix seconds: 2000 ms only
  j = rows("?limit=2");
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_TRUE(j["truncated"].get<bool>());
  EXPECT_EQ(j["rows"][0]["received_unix_ms"], 3000);  // newest first
  EXPECT_FALSE(rows("?limit=3")["truncated"].get<bool>());
  EXPECT_NE(ErrorOf(c.Get("/api/history?limit=abc"), 400).find("limit"), std::string::npos);
  EXPECT_NE(ErrorOf(c.Get("/api/history?limit=0"), 400).find("limit"), std::string::npos);
  EXPECT_NE(ErrorOf(c.Get("/api/history?level=bogus"), 400).find("bogus"), std::string::npos);
  EXPECT_NE(ErrorOf(c.Get("/api/history?since=yesterday"), 400).find("since"), std::string::npos);
  ErrorOf(c.Get("/api/history?since=10&until=5"), 400);
  EXPECT_NE(ErrorOf(c.Get("/api/history?levle=system"), 400).find("levle"), std::string::npos);
}

// A server destroyed right after it was made must stop: httplib's stop() is a no-op until the
// listening thread runs, which once left a destructor waiting in join() for ever (the ctest
// timeout bounds this test if it comes back).
TEST_F(WebServerTest, StartedAndDestroyedAtOnceManyTimesItAlwaysStops) {
  WebServerOptions w;
  w.port = 0;
  w.web_root = FDI_WEB_ROOT;
  w.db = db_;
  int last_port = 0;
  for (int i = 0; i < 200; ++i) {
    WebServer s(w, hub_.get());
    last_port = s.port();
  }
  // The last one is gone: its port no longer answers.
  httplib::Client c("127.0.0.1", last_port);
  c.set_connection_timeout(1, 0);
  EXPECT_FALSE(c.Get("/api/state"));
}

TEST_F(WebServerTest, ASecondServerOnTheSamePortIsRefusedClearly) {
  WebServerOptions w;
  w.port = server_->port();
  w.web_root = FDI_WEB_ROOT;
  w.db = db_;
  try {
    WebServer second(w, hub_.get());
    FAIL() << "a second server bound the same port";
  } catch (const WebError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(w.port)),
              std::string::npos)
        << e.what();
  }
}

// Fifty connections that send nothing took every worker and /api/state waited 8 s
// (httplib kept each idle connection for its keep-alive timeout, 24 workers). The API answers
// beside them within 2 s.
TEST_F(WebServerTest, IdleConnectionsDoNotStarveTheApi) {
  std::vector<int> idle;
  for (int i = 0; i < 50; ++i) {
    const int fd = Connect(server_->port());
    ASSERT_GE(fd, 0);
    idle.push_back(fd);
  }
  std::this_thread::sleep_for(300ms);  // all accepted and waiting for their requests
  httplib::Client c("127.0.0.1", server_->port());
  c.set_read_timeout(20, 0);
  const auto start = std::chrono::steady_clock::now();
  auto r = c.Get("/api/state");
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  std::printf("[ measured ] /api/state beside 50 idle connections: %lld ms\n",
              static_cast<long long>(took.count()));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(took, 2s);
  for (int fd : idle) ::close(fd);
}

// Fifty slowloris connections (a request sent a byte at a time) made /api/state
// time out for 40 s. The API answers beside them within 2 s.
TEST_F(WebServerTest, SlowlorisConnectionsDoNotStarveTheApi) {
  std::vector<int> slow;
  for (int i = 0; i < 50; ++i) {
    const int fd = Connect(server_->port());
    ASSERT_GE(fd, 0);
    slow.push_back(fd);
  }
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    const std::string request =
        "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(1000, 'x');
    for (std::size_t k = 0; k < request.size() && !stop; ++k) {
      for (int fd : slow) ::send(fd, &request[k], 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(100ms);
    }
  });
  std::this_thread::sleep_for(500ms);
  httplib::Client c("127.0.0.1", server_->port());
  c.set_read_timeout(60, 0);
  const auto start = std::chrono::steady_clock::now();
  auto r = c.Get("/api/state");
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  std::printf("[ measured ] /api/state beside 50 slowloris connections: %lld ms\n",
              static_cast<long long>(took.count()));
  stop = true;
  trickle.join();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(took, 2s);
  for (int fd : slow) ::close(fd);
}

// The server of these tests with `limits`.
std::unique_ptr<WebServer> LimitedServer(const std::string& db, WebHub* hub, WebLimits limits) {
  WebServerOptions w;
  w.port = 0;
  w.web_root = FDI_WEB_ROOT;
  w.db = db;
  w.limits = limits;
  return std::make_unique<WebServer>(w, hub);
}

// A request has request_timeout to arrive whole, however it trickles in; a connection left
// silent is closed after as long.
TEST_F(WebServerTest, ARequestMustArriveWithinTheRequestTimeout) {
  WebLimits limits;
  limits.request_timeout = 1s;
  auto server = LimitedServer(db_, hub_.get(), limits);
  const int idle = Connect(server->port());
  const int slow = Connect(server->port());
  ASSERT_GE(idle, 0);
  ASSERT_GE(slow, 0);
  const auto start = std::chrono::steady_clock::now();
  const std::string request = "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  std::string answer;
  bool closed = false;
  for (std::size_t k = 0; !closed && std::chrono::steady_clock::now() - start < 4s; ++k) {
    if (k < request.size()) ::send(slow, &request[k], 1, MSG_NOSIGNAL);
    closed = ClosedWithin(slow, 100ms);
  }
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(closed) << "a request sent a byte every 100 ms was still read after 4 s";
  EXPECT_LT(took, 2500ms);
  EXPECT_TRUE(ClosedWithin(idle, 2s)) << "an idle connection was kept";
  ::close(idle);
  ::close(slow);
  // A request that comes whole in time is answered, and its connection kept for the next.
  httplib::Client c("127.0.0.1", server->port());
  c.set_keep_alive(true);
  for (int i = 0; i < 3; ++i) {
    auto r = c.Get("/api/state");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
}

// The event stream is long-lived by design: only its request has request_timeout.
TEST_F(WebServerTest, AnEventStreamOutlivesTheRequestTimeout) {
  WebLimits limits;
  limits.request_timeout = 1s;
  auto server = LimitedServer(db_, hub_.get(), limits);
  httplib::Client events("127.0.0.1", server->port());
  events.set_read_timeout(10, 0);
  std::string received;
  std::atomic<bool> got_alarm{false};
  std::thread reader([&] {
    events.Get("/api/events", [&](const char* data, std::size_t n) {
      received.append(data, n);
      got_alarm = received.find("event: alarm\n") != std::string::npos;
      return !got_alarm;
    });
  });
  while (hub_->open_streams() == 0) std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(2500ms);
  ASSERT_EQ(hub_->open_streams(), 1);
  hub_->UpdateAlarm(*board_.Find("p0/system/r1"));
  reader.join();
  EXPECT_TRUE(got_alarm) << received;
}

// Beyond loopback's own address, one client address holds at most connections_per_address
// connections; more are closed at once, and other clients are served.
TEST_F(WebServerTest, OneClientAddressHoldsAtMostItsConnections) {
  WebLimits limits;
  limits.connections_per_address = 4;
  auto server = LimitedServer(db_, hub_.get(), limits);
  std::vector<int> held;
  for (int i = 0; i < 4; ++i) {
    const int fd = Connect(server->port(), "127.0.0.2");
    if (fd < 0) GTEST_SKIP() << "cannot connect from 127.0.0.2 here";
    held.push_back(fd);
  }
  std::this_thread::sleep_for(200ms);
  const int fifth = Connect(server->port(), "127.0.0.2");
  ASSERT_GE(fifth, 0);
  EXPECT_TRUE(ClosedWithin(fifth, 1s)) << "a fifth connection from 127.0.0.2 was kept";
  ::close(fifth);
  for (int fd : held) EXPECT_FALSE(ClosedWithin(fd, 10ms)) << "one of the first four was closed";
  httplib::Client local("127.0.0.1", server->port());  // 127.0.0.1: another address
  auto r = local.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  // One of the four closed: its address may connect again.
  ::close(held.back());
  held.pop_back();
  std::this_thread::sleep_for(200ms);
  const int again = Connect(server->port(), "127.0.0.2");
  ASSERT_GE(again, 0);
  const std::string get =
      "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server->port()) +
      "\r\nConnection: close\r\n\r\n";
  ::send(again, get.data(), get.size(), MSG_NOSIGNAL);
  EXPECT_EQ(StatusOf(ReadToEnd(again)), 200);
  ::close(again);
  for (int fd : held) ::close(fd);
}

// An acknowledgement with `Content-Length: abc` was taken as one without a body.
// A length that is not digits, two different lengths, or a length beside Transfer-Encoding
// are 400s (the API's JSON error), and the connection is closed.
TEST_F(WebServerTest, AMalformedContentLengthIs400) {
  const std::string head = "POST /api/alarms/p0/system/r1/ack HTTP/1.1\r\nHost: 127.0.0.1:" +
                           std::to_string(server_->port()) +
                           "\r\nContent-Type: application/json\r\n";
  const std::vector<std::string> framings{
      "Content-Length: abc\r\n",
      "Content-Length: 2x\r\n",
      "Content-Length: -1\r\n",
      "Content-Length: +2\r\n",
      "Content-Length: 0x2\r\n",
      "Content-Length: 2\r\nContent-Length: 3\r\n",
      "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n",
  };
  for (const std::string& framing : framings) {
    const std::string answer = Exchange(server_->port(), head + framing + "\r\n{}");
    EXPECT_EQ(StatusOf(answer), 400) << framing << answer;
    const Json j = Json::parse(BodyOf(answer), nullptr, false);
    EXPECT_TRUE(j.is_object() && j["status"] == 400) << framing << answer;
    const std::string error = j.is_object() ? j.value("error", "") : "";
    EXPECT_TRUE(error.find("Content-Length") != std::string::npos) << framing << error;
  }
  EXPECT_EQ(board_.Find("p0/system/r1")->state(), IsaState::kUnacknowledged);
  // A well-framed one is taken.
  const std::string answer =
      Exchange(server_->port(), head + "Content-Length: 2\r\nConnection: close\r\n\r\n{}");
  EXPECT_EQ(StatusOf(answer), 200) << answer;
  EXPECT_EQ(board_.Find("p0/system/r1")->state(), IsaState::kAcknowledged);
}

// /index.html%00.js served index.html (as JavaScript). Paths with control
// characters or `..` serve no file: 400, the API's JSON error.
TEST_F(WebServerTest, PathsWithControlCharactersOrDotDotServeNoFile) {
  const std::vector<std::string> paths{"/index.html%00.js",
                                       "/index.html%00",
                                       "/app.js%0a",
                                       "/%01index.html",
                                       "/app.js%7f",
                                       "/%2e%2e/README.md",
                                       "/vendor/uplot/../../index.html",
                                       "/..%2fweb_server.cpp",
                                       "/index.html%5c..%5capp.js"};
  for (const std::string& path : paths) {
    const std::string answer =
        Exchange(server_->port(),
                 "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server_->port()) +
                     "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(StatusOf(answer), 400) << path << "\n" << answer;
    const Json j = Json::parse(BodyOf(answer), nullptr, false);
    EXPECT_TRUE(j.is_object() && j["status"] == 400 && j["error"].is_string()) << path;
    EXPECT_EQ(answer.find("platoon-fdi console"), std::string::npos) << path;
  }
  // The page itself is still there.
  auto r = Client().Get("/index.html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

// A 1000-row request answered 618 kB. At most 500 rows a request (the default);
// a larger limit is a 400 that says so.
TEST_F(WebServerTest, HistoryIsCappedAt500RowsARequest) {
  for (std::uint64_t seq = 10; seq < 610; ++seq) {
    Insert(Change("p0/system/r2", msg::LEVEL_SYSTEM, seq % 2 == 0, seq),
           4000 + static_cast<std::int64_t>(seq));
  }
  auto c = Client();
  auto r = c.Get("/api/history");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  Json j = Json::parse(r->body);
  EXPECT_EQ(j["rows"].size(), 500u);
  EXPECT_TRUE(j["truncated"].get<bool>());
  EXPECT_LT(r->body.size(), 400u * 1024) << "500 rows";
  r = c.Get("/api/history?limit=500");
  ASSERT_TRUE(r);
  EXPECT_EQ(Json::parse(r->body)["rows"].size(), 500u);
  for (const char* limit : {"501", "1000", "10000", "99999999999"}) {
    const std::string error =
        ErrorOf(c.Get((std::string("/api/history?limit=") + limit).c_str()), 400);
    EXPECT_NE(error.find("1..500"), std::string::npos) << limit << ": " << error;
  }
}

TEST(WebServer, AMissingPageIsRefusedClearly) {
  const std::string db = TempDb("web_root");
  AlarmStore store(db);
  WebHub hub({});
  WebServerOptions w;
  w.port = 0;
  w.web_root = "/nonexistent/web";
  w.db = db;
  EXPECT_THROW(
      {
        try {
          WebServer s(w, &hub);
        } catch (const WebError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/web/public/index.html"),
                    std::string::npos);
          throw;
        }
      },
      WebError);
}

TEST(StatusPointJson, PlottedValuesKeepSixSignificantDigits) {
  msg::FleetStatus s = Status(12.34, 20);
  for (std::size_t j = 0; j < s.spacing_m().size(); ++j) {
    s.spacing_m()[j] = 0.49752411366631877 + 1e-3 * static_cast<double>(j);
    s.residual()[j] = -0.0123456789;
  }
  const std::string text = StatusPointJson(s, 0, StatusDetail::kPlotted);
  const Json j = Json::parse(text);
  EXPECT_DOUBLE_EQ(j["spacing_m"][0].get<double>(), 0.497524);
  EXPECT_DOUBLE_EQ(j["residual"][0].get<double>(), -0.0123457);
  EXPECT_DOUBLE_EQ(j["t_s"].get<double>(), 12.34);
  EXPECT_TRUE(j["vehicles"][0]["ratio"][5].is_null());
  ASSERT_EQ(j["component_residuals"].size(), 6u);
  EXPECT_EQ(j["component_residuals"][4]["name"], "R5");
  EXPECT_EQ(j["component_residuals"][4]["label"], "GPS");
  EXPECT_LT(text.size(), 2800u) << "a 20-vehicle trend StatusPoint";
  EXPECT_FALSE(j["vehicles"][0].contains("net"));
  EXPECT_FALSE(j.contains("network"));
}

TEST(StatusPointJson, TheLiveStatusCarriesTheNetworkFigures) {
  msg::FleetStatus s = Status(12.34, 20);
  s.vehicles()[3].loss_pct(2.5);
  s.vehicles()[3].latency_p50_ms(0.41234567);
  s.vehicles()[3].latency_p99_ms(std::nan(""));
  s.vehicles()[3].samples_received(1000);
  s.vehicles()[3].samples_lost(25);
  s.vehicles()[3].late_samples(4);
  s.vehicles()[3].duplicate_samples(1);
  s.vehicles()[3].seq_restarts(2);
  for (msg::VehicleStatus& v : s.vehicles()) v.clock_stratum(-1);
  s.vehicles()[3].host_clock_offset_ms(-300.125);
  s.vehicles()[3].clock_uncertainty_ms(0.25);
  s.vehicles()[3].clock_round_trip_ms(0.5);
  s.vehicles()[3].clock_stratum(1);
  s.network_window_s(10.0);
  s.latency_method("one-way, needs clock sync");
  s.window_frames(1000);
  s.window_incomplete_frames(7);
  s.bridged_samples(9);
  const std::string text = StatusPointJson(s, 0);
  const Json j = Json::parse(text);
  const Json& net = j["vehicles"][3]["net"];
  EXPECT_DOUBLE_EQ(net["loss_pct"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(net["p50_ms"].get<double>(), 0.412346);
  EXPECT_TRUE(net["p99_ms"].is_null());
  EXPECT_EQ(net["received"], 1000);
  EXPECT_EQ(net["lost"], 25);
  EXPECT_EQ(net["late"], 4);
  EXPECT_EQ(net["duplicate"], 1);
  EXPECT_EQ(net["restarts"], 2);
  const Json& clock = j["vehicles"][3]["clock"];
  EXPECT_DOUBLE_EQ(clock["host_offset_ms"].get<double>(), -300.125);
  EXPECT_DOUBLE_EQ(clock["uncertainty_ms"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(clock["round_trip_ms"].get<double>(), 0.5);
  EXPECT_EQ(clock["stratum"], 1);
  EXPECT_FALSE(j["vehicles"][2].contains("clock")) << "an agent that did not answer";
  EXPECT_TRUE(j["network"]["console_clock_offset_ms"].is_null());
  EXPECT_EQ(j["network"]["window_s"], 10.0);
  EXPECT_EQ(j["network"]["latency_method"], "one-way, needs clock sync");
  EXPECT_EQ(j["network"]["window_frames"], 1000);
  EXPECT_EQ(j["network"]["window_incomplete_frames"], 7);
  EXPECT_EQ(j["network"]["bridged_samples"], 9);
  EXPECT_LT(text.size(), 5000u) << "a 20-vehicle live StatusPoint";
  // With every agent's clock known it grows by about 80 bytes a vehicle.
  for (msg::VehicleStatus& v : s.vehicles()) v = s.vehicles()[3];
  EXPECT_LT(StatusPointJson(s, 0).size(), 7000u) << "a 20-vehicle live StatusPoint with clocks";
}

TEST(EventStream, ASlowReaderIsClosedRatherThanLosingEvents) {
  WebHubOptions o;
  o.stream_backlog = 8;
  WebHub hub(o);
  std::shared_ptr<EventStream> s = hub.OpenStream();
  ASSERT_TRUE(s);
  AlarmBoard board;
  const BoardEntry* e =
      board.Apply({1, Change("p0/system/r1", msg::LEVEL_SYSTEM, true, 1), 1, false});
  ASSERT_NE(e, nullptr);
  for (int i = 0; i < 20; ++i) hub.UpdateAlarm(*e);
  std::string frame;
  // Closed, with nothing half-delivered: its page reconnects and gets a snapshot.
  EXPECT_EQ(s->Wait(&frame, 10ms), EventStream::Next::kClosed);
}

TEST(EventStream, NoMoreThanMaxStreams) {
  WebHubOptions o;
  o.max_streams = 2;
  WebHub hub(o);
  auto a = hub.OpenStream(), b = hub.OpenStream();
  EXPECT_TRUE(a && b);
  EXPECT_FALSE(hub.OpenStream());
  a.reset();  // a closed stream frees its place
  EXPECT_TRUE(hub.OpenStream());
}

}  // namespace
}  // namespace fdi::services

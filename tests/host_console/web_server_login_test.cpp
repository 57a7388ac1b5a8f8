// The web console's server with TLS and a login, in process (services/host_console/
// web_server.hpp, web_login.hpp): every page and route without a session is refused (401, the
// page redirected to the login), the login sets a session cookie with its flags, failures lock
// out (429 with Retry-After), an acknowledgement is the session's operator's, logout ends the
// session, plain HTTP on the TLS port gets no answer, and beyond loopback TLS and a login are
// required. The login page itself is tested in a browser (web_console_tls_test.sh).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "fdi/common/error.hpp"
#include "raw_connection.hpp"
#include "test_certificates.hpp"
#include "web_json.hpp"
#include "web_server.hpp"

namespace fdi::services {
namespace {

using raw_tcp::ClosedWithin;
using raw_tcp::Connect;

using Json = nlohmann::json;
using namespace std::chrono_literals;

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/web_login_server_" + std::to_string(getpid()) + "_" + name;
}

// Options of a server on a free loopback port, plain HTTP, no login; its history `db` made.
WebServerOptions PlainOptions(const std::string& db_name) {
  WebServerOptions w;
  w.port = 0;
  w.web_root = FDI_WEB_ROOT;
  w.db = Temp(db_name);
  AlarmStore store(w.db);  // the server opens it read-only: it must exist
  return w;
}

// An accounts file with one operator (cheap scrypt parameters).
void WriteAccount(const std::string& path, const std::string& name, const std::string& pw) {
  OperatorAccounts accounts;
  accounts.Add(name, pw, {1u << 10, 8, 1});
  accounts.Save(path);
}

msg::Alarm Raised(const std::string& id) {
  msg::Alarm a;
  a.alarm_id(id);
  a.monitor_run("run1");
  a.seq(1);
  a.level(msg::LEVEL_SYSTEM);
  a.event(msg::EVENT_ALARM_RAISED);
  a.state(msg::STATE_RAISED);
  a.spacing(-1);
  a.vehicle(1);
  a.value(0.1);
  a.threshold(0.01);
  a.onset_s(std::nan(""));
  a.t_s(12.5);
  a.message("test alarm " + id);
  return a;
}

// Self-signed certificate, an accounts file with alice, and a server with both on loopback;
// a stand-in for the console's loop answers acknowledgements (as in web_server_test.cpp).
class LoginServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = Temp("alarms.sqlite");
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db_ + suffix).c_str());
    cert_ = Temp("cert.pem");
    key_ = Temp("key.pem");
    users_ = Temp("users");
    testing::WriteSelfSigned(cert_, key_);
    WriteAccount(users_, "alice", "alice-pw");
    store_ = std::make_unique<AlarmStore>(db_);
    for (const char* id : {"p0/system/r1", "p0/system/r2"}) {
      const msg::Alarm a = Raised(id);
      board_.Apply({*store_->Insert(a, 1000), a, 1000, false});
    }
    hub_ = std::make_unique<WebHub>(WebHubOptions{});
    hub_->SetBoard(board_);
    options_.port = 0;
    options_.web_root = FDI_WEB_ROOT;
    options_.db = db_;
    options_.tls_cert = cert_;
    options_.tls_key = key_;
    options_.users_file = users_;
    options_.login.max_failures = 3;
    server_ = std::make_unique<WebServer>(options_, hub_.get());
    loop_ = std::thread([this] {
      while (!stop_) {
        for (AckRequest& r : hub_->TakeAckRequests()) {
          if (board_.Find(r.alarm_id) == nullptr) {
            r.reply.set_value({404, ErrorJson(404, "no alarm " + r.alarm_id)});
            continue;
          }
          if (const BoardEntry* e = board_.Acknowledge({r.alarm_id, r.operator_name, 5000}))
            hub_->UpdateAlarm(*e);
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
    for (const std::string& f : {cert_, key_, users_}) std::remove(f.c_str());
  }
  std::unique_ptr<httplib::SSLClient> Client() {
    auto c = std::make_unique<httplib::SSLClient>("127.0.0.1", server_->port());
    c->enable_server_certificate_verification(false);
    c->set_read_timeout(5, 0);
    return c;
  }
  // Logs alice in; returns the Cookie header that carries her session.
  httplib::Headers LogIn() {
    auto r = Client()->Post("/api/login", R"({"user": "alice", "password": "alice-pw"})",
                            "application/json");
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, 200) << r->body;
    const std::string cookie = r->get_header_value("Set-Cookie");
    return {{"Cookie", cookie.substr(0, cookie.find(';'))}};
  }
  static void ExpectError(const httplib::Result& r, int status, const std::string& what) {
    ASSERT_TRUE(r) << what << ": no answer";
    EXPECT_EQ(r->status, status) << what << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << what;
    const Json j = Json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j["error"].is_string() && j["status"] == status)
        << what << ": " << r->body;
  }

  std::string db_, cert_, key_, users_;
  std::unique_ptr<AlarmStore> store_;
  AlarmBoard board_;
  std::unique_ptr<WebHub> hub_;
  WebServerOptions options_;
  std::unique_ptr<WebServer> server_;
  std::thread loop_;
  std::atomic<bool> stop_{false};
};

TEST_F(LoginServerTest, ServesHttpsWithALogin) {
  EXPECT_TRUE(server_->tls());
  EXPECT_TRUE(server_->login_required());
  EXPECT_EQ(server_->url(), "https://127.0.0.1:" + std::to_string(server_->port()) + "/");
}

TEST_F(LoginServerTest, WithoutASessionEveryPageAndRouteIsRefused) {
  auto c = Client();
  for (const char* path : {"/api/state", "/api/events", "/api/history", "/api/session",
                           "/api/no-such-route", "/app.js", "/vendor/uplot/uPlot.iife.min.js",
                           "/no/such/page.html", "/api/history?level=system"}) {
    ExpectError(c->Get(path), 401, path);
  }
  for (const char* path : {"/api/alarms/p0%2Fsystem%2Fr1/ack", "/api/logout", "/api/state"}) {
    ExpectError(c->Post(path, "{}", "application/json"), 401, path);
  }
  // A forged or stale cookie is no session.
  ExpectError(c->Get("/api/state", {{"Cookie", "fdi_session=" + std::string(64, 'a')}}), 401,
              "forged cookie");
  EXPECT_EQ(board_.Find("p0/system/r1")->state(), IsaState::kUnacknowledged);
  // The page itself: to the login page.
  for (const char* path : {"/", "/index.html"}) {
    auto r = c->Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 303) << path;
    EXPECT_EQ(r->get_header_value("Location"), "/login.html");
  }
  // The login page and what it needs are public.
  for (const char* path : {"/login.html", "/login.js", "/style.css"}) {
    auto r = c->Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << path;
  }
}

// A refused request's body is read before the answer: the next request on the same (kept
// alive) connection is not mistaken for its rest.
TEST_F(LoginServerTest, ARefusedPostLeavesTheConnectionUsable) {
  auto c = Client();
  c->set_keep_alive(true);
  ExpectError(
      c->Post("/api/alarms/p0%2Fsystem%2Fr1/ack", R"({"operator": "x"})", "application/json"), 401,
      "ack without a session");
  ExpectError(c->Post("/api/nowhere", "{}", "application/json"), 401, "unknown POST route");
  auto r = c->Get("/login.html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = c->Post("/api/login", R"({"user": "alice", "password": "alice-pw"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
}

TEST_F(LoginServerTest, ALoginSetsASecureHttpOnlyStrictSessionCookie) {
  auto r = Client()->Post("/api/login", R"({"user": "alice", "password": "alice-pw"})",
                          "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(Json::parse(r->body)["user"], "alice");
  const std::string cookie = r->get_header_value("Set-Cookie");
  EXPECT_TRUE(std::regex_match(
      cookie, std::regex("fdi_session=[0-9a-f]{64}; HttpOnly; Secure; SameSite=Strict; Path=/")))
      << cookie;
  EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store");
}

TEST_F(LoginServerTest, WithASessionEveryPageAndRouteAnswers) {
  const httplib::Headers session = LogIn();
  auto c = Client();
  for (const char* path : {"/", "/index.html", "/app.js", "/api/state", "/api/history",
                           "/api/session", "/login.html"}) {
    auto r = c->Get(path, session);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path << ": " << r->body;
  }
  const Json s = Json::parse(c->Get("/api/session", session)->body);
  EXPECT_EQ(s["user"], "alice");
  EXPECT_EQ(s["login"], true);
  EXPECT_EQ(s["idle_timeout_s"], 8 * 3600);
  // The event stream opens (its snapshot first).
  std::string received;
  c->Get("/api/events", session, [&](const char* data, std::size_t n) {
    received.append(data, n);
    return received.find("event: snapshot") == std::string::npos;
  });
  EXPECT_NE(received.find("event: snapshot"), std::string::npos) << received;
  // Unknown routes are 404 again, for one logged in.
  ExpectError(c->Get("/api/no-such-route", session), 404, "unknown route");
}

TEST_F(LoginServerTest, AWrongPasswordAndAnUnknownUserGetTheSameAnswer) {
  auto c = Client();
  auto wrong =
      c->Post("/api/login", R"({"user": "alice", "password": "nope"})", "application/json");
  auto unknown =
      c->Post("/api/login", R"({"user": "mallory", "password": "nope"})", "application/json");
  ExpectError(wrong, 401, "wrong password");
  ExpectError(unknown, 401, "unknown user");
  EXPECT_EQ(wrong->body, unknown->body);
  EXPECT_FALSE(wrong->has_header("Set-Cookie"));
  ExpectError(c->Post("/api/login", R"({"user": "alice"})", "application/json"), 400,
              "no password");
  ExpectError(
      c->Post("/api/login", "user=alice&password=alice-pw", "application/x-www-form-urlencoded"),
      415, "a form post");
}

TEST_F(LoginServerTest, AMadeUpNameIsRefusedLikeAnUnknownOne) {
  auto c = Client();
  const Json body{{"user", std::string(5000, 'x') + "\n"}, {"password", "alice-pw"}};
  ExpectError(c->Post("/api/login", body.dump(), "application/json"), 401, "a 5000-byte name");
  // Counted against the address, not against alice.
  auto r =
      c->Post("/api/login", R"({"user": "alice", "password": "alice-pw"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
}

TEST_F(LoginServerTest, RepeatedFailuresAreRefusedWith429AndRetryAfter) {
  auto c = Client();
  for (int k = 0; k < 3; ++k) {
    ExpectError(
        c->Post("/api/login", R"({"user": "alice", "password": "guess"})", "application/json"), 401,
        "failure " + std::to_string(k));
  }
  // Locked now: even the right password is refused, saying when to come back.
  auto r =
      c->Post("/api/login", R"({"user": "alice", "password": "alice-pw"})", "application/json");
  ExpectError(r, 429, "locked out");
  const int retry = std::stoi(r->get_header_value("Retry-After"));
  EXPECT_GT(retry, 250);
  EXPECT_LE(retry, 300);
  EXPECT_NE(r->body.find("try again in"), std::string::npos) << r->body;
}

TEST_F(LoginServerTest, AnAcknowledgementIsTheSessionsOperators) {
  const httplib::Headers session = LogIn();
  auto c = Client();
  auto r = c->Post("/api/alarms/p0%2Fsystem%2Fr1/ack", session, "{}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(Json::parse(r->body)["ack_operator"], "alice");
  // Naming someone else is refused; naming oneself is fine.
  r = c->Post("/api/alarms/p0%2Fsystem%2Fr2/ack", session, R"({"operator": "bob"})",
              "application/json");
  ExpectError(r, 403, "another operator");
  EXPECT_NE(r->body.find("logged in as 'alice'"), std::string::npos) << r->body;
  EXPECT_EQ(board_.Find("p0/system/r2")->state(), IsaState::kUnacknowledged);
  r = c->Post("/api/alarms/p0%2Fsystem%2Fr2/ack", session, R"({"operator": "alice"})",
              "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(board_.Find("p0/system/r2")->ack->operator_name, "alice");
}

TEST_F(LoginServerTest, LogoutEndsTheSession) {
  const httplib::Headers session = LogIn();
  auto c = Client();
  auto r = c->Post("/api/logout", session, "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  const std::string cleared = r->get_header_value("Set-Cookie");
  EXPECT_NE(cleared.find("fdi_session=;"), std::string::npos) << cleared;
  EXPECT_NE(cleared.find("Max-Age=0"), std::string::npos) << cleared;
  ExpectError(c->Get("/api/state", session), 401, "after logout");
  ExpectError(c->Get("/api/session", session), 401, "session after logout");
}

TEST_F(LoginServerTest, AnOpenEventStreamEndsWithItsSession) {
  const httplib::Headers session = LogIn();
  std::atomic<bool> snapshot{false}, ended{false};
  std::thread reader([&] {
    auto c = Client();
    c->set_read_timeout(20, 0);
    std::string received;
    c->Get("/api/events", session, [&](const char* data, std::size_t n) {
      received.append(data, n);
      if (received.find("event: snapshot") != std::string::npos) snapshot = true;
      return true;
    });
    ended = true;
  });
  while (!snapshot) std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(ended);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = Client()->Post("/api/logout", session, "{}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  reader.join();  // the ctest timeout bounds this if the stream outlived its session
  EXPECT_TRUE(ended);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
}

TEST_F(LoginServerTest, TheOriginOfTheHttpsPageIsItsOwn) {
  const httplib::Headers session = LogIn();
  httplib::Headers h = session;
  const std::string port = std::to_string(server_->port());
  h.emplace("Origin", "https://127.0.0.1:" + port);
  auto r = Client()->Get("/api/state", h);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  h = session;
  h.emplace("Origin", "http://127.0.0.1:" + port);  // not the page's scheme
  ExpectError(Client()->Get("/api/state", h), 403, "http origin");
}

TEST_F(LoginServerTest, PlainHttpOnTheTlsPortGetsNoAnswer) {
  httplib::Client plain("127.0.0.1", server_->port());
  plain.set_connection_timeout(2, 0);
  plain.set_read_timeout(2, 0);
  auto r = plain.Get("/api/state");
  EXPECT_FALSE(r) << "an HTTP answer on the TLS port: " << r->status;
  // The server still serves HTTPS after it.
  ExpectError(Client()->Get("/api/state"), 401, "after plain HTTP");
}

// Connections that never finish a handshake, and a request sent a byte at
// a time through TLS, hold no worker past request_timeout; the others are served meanwhile.
TEST_F(LoginServerTest, SilentAndSlowTlsClientsDoNotStarveTheOthers) {
  WebServerOptions o = options_;
  o.limits.request_timeout = 1s;
  WebServer server(o, hub_.get());
  std::vector<int> silent;
  for (int i = 0; i < 40; ++i) {
    silent.push_back(Connect(server.port()));
    ASSERT_GE(silent.back(), 0);
  }
  // A TLS client that sends its request one byte every 100 ms.
  SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
  ASSERT_NE(ctx, nullptr);
  const int slow_fd = Connect(server.port());
  ASSERT_GE(slow_fd, 0);
  SSL* slow = SSL_new(ctx);
  SSL_set_fd(slow, slow_fd);
  ASSERT_EQ(SSL_connect(slow), 1);
  const auto start = std::chrono::steady_clock::now();
  std::atomic<bool> cut{false};
  std::thread trickle([&] {
    const std::string request =
        "GET /login.html HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(100, 'x');
    for (char ch : request) {
      if (SSL_write(slow, &ch, 1) <= 0) break;
      std::this_thread::sleep_for(100ms);
      if (std::chrono::steady_clock::now() - start > 5s) break;
    }
    cut = true;
  });
  auto c = Client();
  const auto asked = std::chrono::steady_clock::now();
  auto r = c->Get("/login.html");
  EXPECT_LT(std::chrono::steady_clock::now() - asked, 2s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  // The silent ones are closed after about request_timeout, the slow one too.
  for (int fd : silent) {
    EXPECT_TRUE(ClosedWithin(fd, 3s)) << "a connection that never began TLS was kept";
    ::close(fd);
  }
  EXPECT_TRUE(ClosedWithin(slow_fd, 3s)) << "a request sent a byte every 100 ms was still read";
  trickle.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 4500ms);
  SSL_free(slow);
  ::close(slow_fd);
  SSL_CTX_free(ctx);
}

TEST(WebExposure, BeyondLoopbackNeedsTlsAndALogin) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.2"));
  EXPECT_TRUE(IsLoopbackAddress("localhost"));
  EXPECT_TRUE(IsLoopbackAddress("::1"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackAddress("::"));
  EXPECT_FALSE(IsLoopbackAddress("192.168.1.10"));
  EXPECT_FALSE(IsLoopbackAddress("console.example"));
  auto refusal = [](const WebServerOptions& o) -> std::string {
    try {
      CheckWebExposure(o);
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  WebServerOptions o;
  EXPECT_EQ(refusal(o), "") << "loopback without TLS or login, as before";
  o.address = "0.0.0.0";
  std::string why = refusal(o);
  EXPECT_NE(why.find("--http-address 0.0.0.0 is beyond loopback"), std::string::npos) << why;
  EXPECT_NE(why.find("--tls-cert FILE --tls-key FILE"), std::string::npos) << why;
  EXPECT_NE(why.find("--users FILE"), std::string::npos) << why;
  o.tls_cert = "c.pem";
  o.tls_key = "k.pem";
  why = refusal(o);
  EXPECT_NE(why.find("missing: a login (--users FILE"), std::string::npos) << why;
  EXPECT_EQ(why.find("--tls-cert FILE"), std::string::npos) << why;
  o.users_file = "users";
  EXPECT_EQ(refusal(o), "");
  o.tls_key.clear();
  EXPECT_NE(refusal(o).find("--tls-cert needs --tls-key"), std::string::npos);
}

TEST(WebExposure, TheServerItselfRefusesBeyondLoopbackWithoutTlsAndBadFiles) {
  WebHub hub({});
  WebServerOptions w = PlainOptions("exposure.sqlite");
  w.address = "0.0.0.0";
  EXPECT_THROW(WebServer(w, &hub), InvalidArgument);
  w.tls_cert = Temp("absent-cert.pem");
  w.tls_key = Temp("absent-key.pem");
  w.users_file = Temp("absent-users");
  try {
    WebServer s(w, &hub);
    FAIL() << "started with a missing certificate";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(w.tls_cert + " (--tls-cert): cannot read it"),
              std::string::npos)
        << e.what();
  }
  testing::WriteSelfSigned(w.tls_cert, w.tls_key);
  try {
    WebServer s(w, &hub);
    FAIL() << "started with a missing accounts file";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(w.users_file), std::string::npos) << e.what();
  }
  WriteAccount(w.users_file, "alice", "pw");
  // With both, it serves on every address: reached on the loopback's.
  WebServer s(w, &hub);
  EXPECT_EQ(s.url(), "https://0.0.0.0:" + std::to_string(s.port()) + "/");
  httplib::SSLClient c("127.0.0.1", s.port());
  c.enable_server_certificate_verification(false);
  auto r = c.Post("/api/login", R"({"user": "alice", "password": "pw"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  for (const std::string& f : {w.tls_cert, w.tls_key, w.users_file}) std::remove(f.c_str());
}

TEST(WebLoginOnPlainLoopback, AUsersFileAloneRequiresTheLoginToo) {
  WebHub hub({});
  WebServerOptions w = PlainOptions("plain.sqlite");
  w.users_file = Temp("plain-users");
  WriteAccount(w.users_file, "alice", "pw");
  WebServer s(w, &hub);
  EXPECT_FALSE(s.tls());
  EXPECT_TRUE(s.login_required());
  httplib::Client c("127.0.0.1", s.port());
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  r = c.Post("/api/login", R"({"user": "alice", "password": "pw"})", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const std::string cookie = r->get_header_value("Set-Cookie");
  r = c.Get("/api/state", {{"Cookie", cookie.substr(0, cookie.find(';'))}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  std::remove(w.users_file.c_str());
}

TEST(WebLoginOnPlainLoopback, WithoutAUsersFileNothingChanges) {
  WebHub hub({});
  WebServer s(PlainOptions("open.sqlite"), &hub);
  EXPECT_FALSE(s.login_required());
  httplib::Client c("127.0.0.1", s.port());
  auto r = c.Get("/api/session");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(Json::parse(r->body), Json::parse(R"({"login": false, "user": null})"));
  r = c.Post("/api/login", R"({"user": "a", "password": "b"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

}  // namespace
}  // namespace fdi::services

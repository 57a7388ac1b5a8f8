#include "web_routes.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "fdi/services/alarm_id.hpp"
#include "web_json.hpp"
#include "web_request.hpp"

namespace fdi::services {

namespace {

constexpr auto kAckTimeout = std::chrono::milliseconds(3000);
constexpr char kSessionCookie[] = "fdi_session";
// What a login page needs before there is a session.
const std::set<std::string> kPublicPaths{"/login.html", "/login.js", "/style.css", "/api/login"};

// The session cookie: not readable by the page's scripts, sent over HTTPS only (and to the
// loopback's http://, which browsers count as secure), never with another site's requests.
std::string SessionCookie(const std::string& value, bool clear) {
  return std::string(kSessionCookie) + "=" + value + "; HttpOnly; Secure; SameSite=Strict; Path=/" +
         (clear ? "; Max-Age=0" : "");
}

}  // namespace

std::vector<WebRoutes::Route> WebRoutes::Table() {
  // {method, path pattern, handler, gated}: the API's every route, registered from here and
  // looked up here for the 405 of a known path with another method.
  std::vector<Route> routes{{"GET", "/api/state", &WebRoutes::ServeState, false, {}},
                            {"GET", "/api/events", &WebRoutes::ServeEvents, false, {}},
                            {"GET", "/api/fleet", &WebRoutes::ServeFleet, false, {}},
                            {"GET", "/api/history", &WebRoutes::ServeHistory, false, {}},
                            {"POST", "/api/alarms/(.+)/ack", &WebRoutes::ServeAck, true, {}},
                            {"POST", "/api/login", &WebRoutes::ServeLogin, true, {}},
                            {"POST", "/api/logout", &WebRoutes::ServeLogout, true, {}},
                            {"GET", "/api/session", &WebRoutes::ServeSession, false, {}},
                            {"GET", "/api/motorway", &WebRoutes::ServeMotorway, false, {}}};
  for (Route& r : routes) r.regex = std::regex(r.pattern);
  return routes;
}

WebRoutes::WebRoutes(const WebServerOptions& options, WebHub* hub, WebLogin* login)
    : options_(options),
      hub_(hub),
      login_(login),
      history_(options.db, /*read_only=*/true),
      routes_(Table()) {}

bool WebRoutes::IsRoute(const std::string& path) const {
  return std::any_of(routes_.begin(), routes_.end(),
                     [&](const Route& r) { return std::regex_match(path, r.regex); });
}

void WebRoutes::Install(httplib::Server& server) {
  using Handled = httplib::Server::HandlerResponse;
  // httplib reads a request's body after this handler: a request refused here leaves its body
  // on the connection, to be taken for the next request's start. So a request with a body is
  // refused here only for another site (and the connection closed), its session checked by
  // its handler (`gated`) or the error handler, once the body has been read.
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    // A body that cannot be framed, or a path no page may have: refused before anything else
    // (nothing about the console is told), the connection closed if a body may follow.
    if (const std::string why = MalformedFraming(req); !why.empty()) {
      res.set_header("Connection", "close");
      SetError(res, 400, why);
      return Handled::Handled;
    }
    if (const std::string why = MalformedPath(req.path); !why.empty() && !IsRoute(req.path)) {
      if (HasBody(req)) res.set_header("Connection", "close");
      SetError(res, 400, "malformed path: " + why);
      return Handled::Handled;
    }
    if (RefuseForeignRequest(req, res)) {
      if (HasBody(req)) res.set_header("Connection", "close");
      return Handled::Handled;
    }
    return !HasBody(req) && RefuseWithoutSession(req, res) ? Handled::Handled : Handled::Unhandled;
  });
  for (const Route& r : routes_) {
    const Serve serve = r.serve;
    httplib::Server::Handler handler;
    if (r.gated) {
      handler = [this, serve](const httplib::Request& req, httplib::Response& res) {
        if (!RefuseWithoutSession(req, res)) (this->*serve)(req, res);
      };
    } else {
      handler = [this, serve](const httplib::Request& req, httplib::Response& res) {
        (this->*serve)(req, res);
      };
    }
    if (std::string(r.method) == "GET") {
      server.Get(r.pattern, std::move(handler));
    } else {
      server.Post(r.pattern, std::move(handler));
    }
  }
  server.set_error_handler(
      [this](const httplib::Request& req, httplib::Response& res) { ServeError(req, res); });
  server.set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        spdlog::error("web: {} {}: {}", req.method, req.path, what);
        SetError(res, 500, what);
      });
  server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    spdlog::debug("web: {} {} -> {}", req.method, req.path, res.status);
  });
}

void WebRoutes::ServeError(const httplib::Request& req, httplib::Response& res) {
  if (!res.body.empty()) return;  // a handler's own error
  // Without a session nothing is told, not even which routes exist.
  if (RefuseWithoutSession(req, res)) return;
  for (const Route& r : routes_) {
    if (std::regex_match(req.path, r.regex) && req.method != r.method) {
      res.set_header("Allow", r.method);
      SetError(res, 405, req.method + " " + req.path + ": this path takes " + r.method);
      return;
    }
  }
  if (res.status == 404) {
    SetError(res, 404, "no such page or route: " + req.method + " " + req.path);
  } else {
    SetError(res, res.status, "malformed HTTP request (HTTP " + std::to_string(res.status) + ")");
  }
}

void WebRoutes::ServeState(const httplib::Request& req, httplib::Response& res) {
  std::optional<std::uint32_t> platoon;
  if (ReadPlatoonQuery(req, res, &platoon)) res.set_content(hub_->StateJson(platoon), kJsonType);
}

void WebRoutes::ServeFleet(const httplib::Request& req, httplib::Response& res) {
  if (!req.params.empty()) {
    SetError(res, 400, "/api/fleet takes no query parameters");
    return;
  }
  res.set_content(hub_->FleetJson(), kJsonType);
}

void WebRoutes::ServeMotorway(const httplib::Request&, httplib::Response& res) {
  // null without one: a page asks on every console, and a 404 would be an error in its log.
  res.set_content(options_.road_json.empty() ? "null" : options_.road_json, kJsonType);
}

void WebRoutes::ServeEvents(const httplib::Request& req, httplib::Response& res) {
  std::optional<std::uint32_t> platoon;
  if (!ReadPlatoonQuery(req, res, &platoon)) return;
  std::shared_ptr<EventStream> stream = hub_->OpenStream(platoon);
  if (!stream) {
    SetError(res, 503, "too many live streams are open; close a console tab");
    return;
  }
  res.set_header("Cache-Control", "no-cache");
  // With a login, the stream lasts as long as its session: it ends within a second of a
  // logout or of its account's removal (the page reconnects, gets 401 and goes to the login).
  // An open stream counts as use of the session (an open console page does not expire).
  WebLogin* session_login = login_;
  const std::string token = login_ ? CookieOf(req, kSessionCookie) : "";
  auto next_check = std::make_shared<std::chrono::steady_clock::time_point>();
  res.set_chunked_content_provider(
      "text/event-stream",
      [stream, session_login, token, next_check](std::size_t, httplib::DataSink& sink) {
        std::string frame;
        // Wakes every second to notice a closed connection; a comment every 10 s keeps
        // proxies and the browser from timing the stream out.
        for (int idle = 1;; ++idle) {
          if (session_login != nullptr && std::chrono::steady_clock::now() >= *next_check) {
            *next_check = std::chrono::steady_clock::now() + std::chrono::seconds(1);
            if (!session_login->SessionUser(token)) {
              sink.done();
              return true;
            }
          }
          switch (stream->Wait(&frame, std::chrono::milliseconds(1000))) {
            case EventStream::Next::kFrame:
              return sink.write(frame.data(), frame.size());
            case EventStream::Next::kClosed:
              sink.done();
              return true;
            case EventStream::Next::kIdle:
              if (!sink.is_writable()) return false;
              if (idle % 10 == 0) {
                static const std::string kPing = ": ping\n\n";
                return sink.write(kPing.data(), kPing.size());
              }
              break;
          }
        }
      },
      [stream](bool) { stream->Close(); });
}

void WebRoutes::ServeHistory(const httplib::Request& req, httplib::Response& res) {
  static const std::set<std::string> kParams{"since", "until", "level", "limit"};
  for (const auto& [name, value] : req.params) {
    if (kParams.count(name) == 0) {
      SetError(res, 400, "unknown query parameter '" + name + "' (since, until, level, limit)");
      return;
    }
  }
  auto param = [&](const char* name) -> std::optional<std::string> {
    if (!req.has_param(name)) return std::nullopt;
    return req.get_param_value(name);
  };
  HistoryQuery q;
  try {
    q = MakeHistoryQuery(param("since"), param("until"), param("level"), param("limit"));
  } catch (const std::invalid_argument& e) {
    SetError(res, 400, e.what());
    return;
  }
  // At most kMaxHistoryRows a request (a larger limit is refused), newest first.
  const std::int64_t limit = q.limit.value_or(kMaxHistoryRows);
  q.limit = limit + 1;  // one more tells whether there are more
  q.newest_first = true;
  std::vector<StoredChange> rows;
  {
    std::lock_guard<std::mutex> lock(history_mutex_);
    rows = history_.History(q);
  }
  const bool truncated = static_cast<std::int64_t>(rows.size()) > limit;
  if (truncated) rows.pop_back();
  std::string body = R"({"rows":[)";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i) body += ',';
    body += ChangeJsonLine(rows[i]);
  }
  body += std::string(R"(],"truncated":)") + (truncated ? "true" : "false") + "}";
  res.set_content(body, kJsonType);
}

void WebRoutes::ServeAck(const httplib::Request& req, httplib::Response& res) {
  // A JSON content type makes a cross-site form or script post need a CORS preflight, which
  // this server never grants: another web page cannot acknowledge alarms behind the operator.
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    SetError(res, 415,
             "an acknowledgement takes Content-Type: application/json (got '" + type + "')");
    return;
  }
  const std::string id = req.matches[1];
  if (!IsWellFormedAlarmId(id)) {
    SetError(res, 400,
             "malformed alarm id '" + id +
                 "': expected p<platoon>/<segment>[/<segment>...] of letters, digits and _ "
                 "(at most 200 characters), e.g. p0/system/r1");
    return;
  }
  std::optional<std::string> named;
  try {
    named = OperatorOf(req.body);
  } catch (const std::invalid_argument& e) {
    SetError(res, 400, e.what());
    return;
  }
  std::string operator_name = named.value_or("web");
  if (login_) {
    // Logged in, an acknowledgement is the session's operator's: a body naming someone else
    // is refused rather than silently rewritten.
    const std::optional<std::string> user = SessionUser(req);
    if (!user) {
      SetError(res, 401, "log in first: no live session");
      return;
    }
    if (named && *named != *user) {
      SetError(res, 403,
               "logged in as '" + *user + "': an acknowledgement cannot name operator '" + *named +
                   "' (leave \"operator\" out, or give your own name)");
      return;
    }
    operator_name = *user;
  }
  const HttpReply reply = hub_->RequestAck(id, operator_name, kAckTimeout);
  res.status = reply.status;
  res.set_content(reply.body, kJsonType);
}

std::optional<std::string> WebRoutes::SessionUser(const httplib::Request& req) {
  const std::string token = CookieOf(req, kSessionCookie);
  if (!login_ || token.empty()) return std::nullopt;
  return login_->SessionUser(token);
}

bool WebRoutes::RefuseWithoutSession(const httplib::Request& req, httplib::Response& res) {
  if (!login_ || kPublicPaths.count(req.path) > 0 || SessionUser(req)) return false;
  if ((req.method == "GET" || req.method == "HEAD") &&
      (req.path == "/" || req.path == "/index.html")) {
    res.status = 303;
    res.set_header("Location", "/login.html");
    res.set_header("Cache-Control", "no-store");
    return true;
  }
  SetError(res, 401,
           "log in first: " + req.method + " " + req.path +
               " needs a session (POST /api/login, or the page /login.html)");
  return true;
}

void WebRoutes::ServeLogin(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  if (!login_) {
    SetError(res, 404, "this console has no login (it was started without --users)");
    return;
  }
  // As for acknowledgements: JSON only, so that another site's form cannot log a browser in.
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    SetError(res, 415, "a login takes Content-Type: application/json (got '" + type + "')");
    return;
  }
  const nlohmann::json j = nlohmann::json::parse(req.body, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("user") || !j["user"].is_string() ||
      !j.contains("password") || !j["password"].is_string()) {
    SetError(res, 400, R"(a login is {"user": "name", "password": "..."})");
    return;
  }
  const std::string user = j["user"].get<std::string>();
  // The name as the log may show it: no control characters, at most 64 bytes.
  std::string shown = user.substr(0, 64);
  for (char& ch : shown) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  }
  const WebLogin::Result r = login_->Login(user, j["password"].get<std::string>(), req.remote_addr);
  switch (r.outcome) {
    case WebLogin::Result::Outcome::kLockedOut:
      spdlog::warn("web: login of '{}' from {} refused: locked out for {} s more", shown,
                   req.remote_addr, r.retry_after.count());
      res.set_header("Retry-After", std::to_string(r.retry_after.count()));
      SetError(
          res, 429,
          "too many failed logins: try again in " + std::to_string(r.retry_after.count()) + " s");
      return;
    case WebLogin::Result::Outcome::kRefused:
      spdlog::warn("web: failed login of '{}' from {}", shown, req.remote_addr);
      SetError(res, 401, "wrong user name or password");
      return;
    case WebLogin::Result::Outcome::kLoggedIn:
      break;
  }
  // A login from a browser that had a session ends the old one.
  const std::string old = CookieOf(req, kSessionCookie);
  if (!old.empty()) login_->Logout(old);
  spdlog::info("web: '{}' logged in from {}", user, req.remote_addr);
  res.set_header("Set-Cookie", SessionCookie(r.token, false));
  const nlohmann::json answer{
      {"login", true}, {"user", user}, {"idle_timeout_s", login_->options().session_idle.count()}};
  res.set_content(answer.dump(), kJsonType);
}

void WebRoutes::ServeLogout(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  if (!login_) {
    SetError(res, 404, "this console has no login (it was started without --users)");
    return;
  }
  const std::optional<std::string> user = SessionUser(req);
  login_->Logout(CookieOf(req, kSessionCookie));
  if (user) spdlog::info("web: '{}' logged out", *user);
  res.set_header("Set-Cookie", SessionCookie("", true));
  res.set_content(R"({"login":true,"user":null})", kJsonType);
}

void WebRoutes::ServeSession(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  nlohmann::json answer{{"login", login_ != nullptr}, {"user", nullptr}};
  if (login_) {
    const std::optional<std::string> user = SessionUser(req);
    if (!user) {  // the gate lets no such request through; a session that just ended
      SetError(res, 401, "log in first: no live session");
      return;
    }
    answer["user"] = *user;
    answer["idle_timeout_s"] = login_->options().session_idle.count();
  }
  res.set_content(answer.dump(), kJsonType);
}

bool WebRoutes::RefuseForeignRequest(const httplib::Request& req, httplib::Response& res) {
  // On loopback only this host's own names are served (a DNS-rebinding page names another),
  // and a request sent by another origin's page is refused.
  const std::string port = std::to_string(port_.load());
  const std::set<std::string> hosts{"127.0.0.1:" + port, "localhost:" + port, "[::1]:" + port,
                                    options_.address + ":" + port};
  if (IsLoopbackAddress(options_.address) && req.has_header("Host") &&
      hosts.count(req.get_header_value("Host")) == 0) {
    SetError(res, 403, "Host '" + req.get_header_value("Host") + "' is not this console");
    return true;
  }
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const std::string host = req.get_header_value("Host");
    const std::string scheme = options_.tls_cert.empty() ? "http://" : "https://";
    if (origin != scheme + host) {
      SetError(res, 403, "requests from the page of " + origin + " are refused");
      return true;
    }
  }
  return false;
}

}  // namespace fdi::services

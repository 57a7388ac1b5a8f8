#pragma once

// The web console's API (web/API.md): its routes, from one table, and the checks in front of
// them (the request's framing and path, another site's requests, the login's session).

#include <httplib.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "alarm_store.hpp"
#include "web_hub.hpp"
#include "web_login.hpp"
#include "web_server.hpp"

namespace fdi::services {

class WebRoutes {
 public:
  /// The routes of `options` (its address, TLS and history), fed by `hub`; `login` null when
  /// no login is required. Opens the history read-only.
  WebRoutes(const WebServerOptions& options, WebHub* hub, WebLogin* login);

  /// Registers the routes and the checks around them (pre-routing, errors, exceptions, the
  /// log) on `server`.
  void Install(httplib::Server& server);
  /// The port the console listens on, which a request's Host must name (on loopback).
  void set_port(int port) { port_ = port; }

 private:
  using Serve = void (WebRoutes::*)(const httplib::Request&, httplib::Response&);
  /// One route: its one method (another method on a known path is a 405), its path pattern
  /// (httplib's regex), and whether its handler checks the session itself, after its body
  /// was read (`gated`; the others' are checked before).
  struct Route {
    const char* method;
    const char* pattern;
    Serve serve;
    bool gated;
    std::regex regex;
  };
  static std::vector<Route> Table();

  /// Whether `path` is one of the routes (their handlers check their own parts).
  bool IsRoute(const std::string& path) const;
  /// The operator of the request's session, if it has a live one.
  std::optional<std::string> SessionUser(const httplib::Request& req);
  /// With a login: answers 401 (a 303 to the login page for the page itself) and returns true
  /// for a request without a live session, unless it is for the login page.
  bool RefuseWithoutSession(const httplib::Request& req, httplib::Response& res);
  /// Answers 403 (and returns true) for a request another site's page may have sent.
  bool RefuseForeignRequest(const httplib::Request& req, httplib::Response& res);
  /// Anything unrouted: a JSON error, 405 where the path is known but not the method.
  void ServeError(const httplib::Request& req, httplib::Response& res);

  void ServeState(const httplib::Request& req, httplib::Response& res);
  void ServeFleet(const httplib::Request& req, httplib::Response& res);
  void ServeMotorway(const httplib::Request& req, httplib::Response& res);
  void ServeEvents(const httplib::Request& req, httplib::Response& res);
  void ServeHistory(const httplib::Request& req, httplib::Response& res);
  void ServeAck(const httplib::Request& req, httplib::Response& res);
  void ServeLogin(const httplib::Request& req, httplib::Response& res);
  void ServeLogout(const httplib::Request& req, httplib::Response& res);
  void ServeSession(const httplib::Request& req, httplib::Response& res);

  const WebServerOptions options_;
  WebHub* const hub_;
  WebLogin* const login_;
  std::atomic<int> port_{0};
  AlarmStore history_;
  std::mutex history_mutex_;
  const std::vector<Route> routes_;
};

}  // namespace fdi::services

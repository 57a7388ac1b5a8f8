#pragma once

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "web_hub.hpp"
#include "web_limits.hpp"
#include "web_login.hpp"

namespace fdi::services {

/// The web server could not start (address in use, web root missing, ...). what() says why.
class WebError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where and what the web console serves. Loopback only unless `address` says otherwise;
/// port 0 takes a free port. `web_root` holds public/ (the page) and node_modules/uplot/dist
/// (uPlot, installed by deploy/setup.sh from npm). Defaults: plain HTTP, no login. With
/// `tls_cert` and `tls_key` (PEM) it serves HTTPS only; with `users_file` (OperatorAccounts)
/// every page and route but the login page needs a session. An address beyond loopback needs
/// both (CheckWebExposure).
struct WebServerOptions {
  std::string address = "127.0.0.1";
  int port = 8080;
  std::string web_root;
  std::string db;  ///< The alarm history, read for GET /api/history.
  std::string tls_cert, tls_key;
  std::string users_file;
  WebLoginOptions login;
  WebLimits limits;
  /// A motorway's road for GET /api/motorway (motorway::RoadJson); "" for none.
  std::string road_json;
};

/// Whether the console would listen on loopback only: `localhost`, 127.0.0.0/8 or ::1.
bool IsLoopbackAddress(const std::string& address);

/// Refuses options that would open the console to the network unprotected: an address beyond
/// loopback without TLS (`--tls-cert`, `--tls-key`) or without a login (`--users`), and a
/// certificate without its key or the reverse. @throws fdi::InvalidArgument saying what is
/// missing.
void CheckWebExposure(const WebServerOptions& options);

/// The web console's HTTP server: the page, the JSON API and the event stream of
/// services/host_console/web/API.md (WebRoutes, answered by cpp-httplib), fed by a WebHub, its
/// connections served under WebLimits (WebConnections, its own threads).
class WebServer {
 public:
  /// Checks the options (CheckWebExposure, CheckTlsFiles, the accounts file), binds and starts
  /// serving. @throws fdi::InvalidArgument (bad options or files), WebError (cannot serve).
  WebServer(const WebServerOptions& options, WebHub* hub);
  /// Closes the streams and stops; returns once every thread of the server has ended.
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const;
  /// http://address:port/, or https:// with TLS.
  std::string url() const;
  bool tls() const;
  /// Whether a login is required (a users file was given).
  bool login_required() const;

  /// Serves `bytes` as the requests of one connection from `remote_addr` would be served (the
  /// same routes, checks and answers, keep-alive and `Connection: close` included, but no TLS
  /// and no deadlines: every byte is there) and returns what the server writes back, without a
  /// socket. For tests and fuzzing (tests/fuzz/web_request_fuzzer.cpp); the server keeps
  /// serving its socket meanwhile.
  std::string ServeBytes(const std::string& bytes, const std::string& remote_addr = "127.0.0.1");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdi::services

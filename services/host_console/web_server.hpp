#pragma once

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "web_hub.hpp"
#include "web_login.hpp"

namespace fdi::services {

/// The web server could not start (address in use, web root missing, ...). what() says why.
class WebError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How the web console shares its worker threads between clients, so that a few slow or idle
/// ones (slowloris: a request sent a byte at a time; connections opened and left silent) cannot
/// keep the others waiting (issue #13). Defaults: `workers` 0 = the hub's stream limit + 64
/// (80, made as connections need them); a request — its line, headers and body, and the TLS
/// handshake before a connection's first — must have arrived whole `request_timeout` (5 s) after
/// its worker began to wait for it, else the connection is closed (an idle keep-alive connection
/// too); at most `keep_alive_requests` (100) requests per connection; at most
/// `connections_per_address` (24) connections at once from one client address, more are closed at
/// once (0: no limit; the loopback addresses 127.0.0.1 and ::1 — the host's own users, a local
/// reverse proxy — are not limited); an answer's write waits at most `write_timeout` (5 s) for the
/// client to read. The event stream (/api/events) is not cut by `request_timeout`: only its request
/// is.
struct WebLimits {
  int workers = 0;
  std::chrono::milliseconds request_timeout{5000};
  int keep_alive_requests = 100;
  int connections_per_address = 24;
  std::chrono::milliseconds write_timeout{5000};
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
};

/// Whether the console would listen on loopback only: `localhost`, 127.0.0.0/8 or ::1.
bool IsLoopbackAddress(const std::string& address);

/// Refuses options that would open the console to the network unprotected: an address beyond
/// loopback without TLS (`--tls-cert`, `--tls-key`) or without a login (`--users`), and a
/// certificate without its key or the reverse. @throws fdi::InvalidArgument saying what is
/// missing.
void CheckWebExposure(const WebServerOptions& options);

/// The web console's HTTP server (cpp-httplib, its own threads): the page, the JSON API and the
/// event stream of services/host_console/web/API.md, fed by a WebHub.
class WebServer {
 public:
  /// Checks the options (CheckWebExposure, CheckTlsFiles, the accounts file), binds and starts
  /// serving. @throws fdi::InvalidArgument (bad options or files), WebError (cannot serve).
  WebServer(const WebServerOptions& options, WebHub* hub);
  /// Closes the streams and stops; returns once the listening thread has ended.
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
  /// Stops the listening thread and joins it.
  void StopListener();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdi::services

#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "web_hub.hpp"

namespace fdi::services {

/// The web server could not start (address in use, web root missing, ...). what() says why.
class WebError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where and what the web console serves. Loopback only unless `address` says otherwise;
/// port 0 takes a free port. `web_root` holds public/ (the page) and node_modules/uplot/dist
/// (uPlot, installed by deploy/setup.sh from npm).
struct WebServerOptions {
  std::string address = "127.0.0.1";
  int port = 8080;
  std::string web_root;
  std::string db;  ///< The alarm history, read for GET /api/history.
};

/// The web console's HTTP server (cpp-httplib, its own threads): the page, the JSON API and the
/// event stream of services/host_console/web/API.md, fed by a WebHub.
class WebServer {
 public:
  /// Binds and starts serving. @throws WebError.
  WebServer(const WebServerOptions& options, WebHub* hub);
  /// Closes the streams and stops; returns once the listening thread has ended.
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const;
  /// http://address:port/
  std::string url() const;

 private:
  /// Stops the listening thread and joins it.
  void StopListener();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdi::services

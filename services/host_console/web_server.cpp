#include "web_server.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "fdi/services/alarm_id.hpp"
#include "host_console_app.hpp"
#include "web_json.hpp"

namespace fdi::services {

namespace {

constexpr char kJson[] = "application/json";
constexpr std::size_t kMaxBodyBytes = 64 * 1024;
constexpr auto kAckTimeout = std::chrono::milliseconds(3000);
constexpr int kDefaultHistoryLimit = 500;
constexpr std::chrono::milliseconds kStartTimeout(5000);

// The API's routes and their one method each (a known path with another method is a 405).
struct Route {
  const char* method;
  std::regex pattern;
};
const std::vector<Route>& Routes() {
  static const std::vector<Route> routes{{"GET", std::regex("/api/state")},
                                         {"GET", std::regex("/api/events")},
                                         {"GET", std::regex("/api/history")},
                                         {"POST", std::regex("/api/alarms/(.+)/ack")}};
  return routes;
}

void SetError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(ErrorJson(status, message), kJson);
}

bool IsLoopback(const std::string& address) {
  return address == "127.0.0.1" || address == "localhost" || address == "::1";
}

// The operator named in an acknowledgement's body ({"operator": "..."}, optional).
std::string OperatorOf(const std::string& body) {
  if (body.empty()) return "web";
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::invalid_argument(
        "the body is not a JSON object (expected {\"operator\": \"name\"})");
  }
  if (!j.contains("operator")) return "web";
  if (!j["operator"].is_string()) throw std::invalid_argument("\"operator\" is not a string");
  const std::string name = j["operator"].get<std::string>();
  if (name.empty() || name.size() > 64) {
    throw std::invalid_argument("\"operator\" must have 1 to 64 characters");
  }
  for (unsigned char ch : name) {
    if (ch < 0x20 || ch == 0x7f) throw std::invalid_argument("\"operator\" has control characters");
  }
  return name;
}

}  // namespace

struct WebServer::Impl {
  WebServerOptions options;
  WebHub* hub;
  httplib::Server server;
  AlarmStore history;
  std::mutex history_mutex;
  std::thread thread;
  // Set by the listening thread once listen_after_bind() has returned.
  std::promise<void> listener_done;
  std::future<void> listener_finished = listener_done.get_future();
  int port = 0;

  Impl(const WebServerOptions& o, WebHub* h)
      : options(o), hub(h), history(o.db, /*read_only=*/true) {}
  void AddRoutes();
  void ServeEvents(httplib::Response& res);
  void ServeHistory(const httplib::Request& req, httplib::Response& res);
  void ServeAck(const httplib::Request& req, httplib::Response& res);
  /// Answers 403 (and returns true) for a request another site's page may have sent.
  bool RefuseForeignRequest(const httplib::Request& req, httplib::Response& res);
};

void WebServer::Impl::ServeEvents(httplib::Response& res) {
  std::shared_ptr<EventStream> stream = hub->OpenStream();
  if (!stream) {
    SetError(res, 503, "too many live streams are open; close a console tab");
    return;
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_chunked_content_provider(
      "text/event-stream",
      [stream](std::size_t, httplib::DataSink& sink) {
        std::string frame;
        // Wakes every second to notice a closed connection; a comment every 10 s keeps
        // proxies and the browser from timing the stream out.
        for (int idle = 1;; ++idle) {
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

void WebServer::Impl::ServeHistory(const httplib::Request& req, httplib::Response& res) {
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
  const std::int64_t limit = q.limit.value_or(kDefaultHistoryLimit);
  q.limit = limit + 1;  // one more tells whether there are more
  q.newest_first = true;
  std::vector<StoredChange> rows;
  {
    std::lock_guard<std::mutex> lock(history_mutex);
    rows = history.History(q);
  }
  const bool truncated = static_cast<std::int64_t>(rows.size()) > limit;
  if (truncated) rows.pop_back();
  std::string body = R"({"rows":[)";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i) body += ',';
    body += ChangeJsonLine(rows[i]);
  }
  body += std::string(R"(],"truncated":)") + (truncated ? "true" : "false") + "}";
  res.set_content(body, kJson);
}

void WebServer::Impl::ServeAck(const httplib::Request& req, httplib::Response& res) {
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
  std::string operator_name;
  try {
    operator_name = OperatorOf(req.body);
  } catch (const std::invalid_argument& e) {
    SetError(res, 400, e.what());
    return;
  }
  const HttpReply reply = hub->RequestAck(id, operator_name, kAckTimeout);
  res.status = reply.status;
  res.set_content(reply.body, kJson);
}

bool WebServer::Impl::RefuseForeignRequest(const httplib::Request& req, httplib::Response& res) {
  // On loopback only this host's own names are served (a DNS-rebinding page names another),
  // and a request sent by another origin's page is refused.
  const std::string port = std::to_string(this->port);
  const std::set<std::string> hosts{"127.0.0.1:" + port, "localhost:" + port, "[::1]:" + port,
                                    options.address + ":" + port};
  if (IsLoopback(options.address) && req.has_header("Host") &&
      hosts.count(req.get_header_value("Host")) == 0) {
    SetError(res, 403, "Host '" + req.get_header_value("Host") + "' is not this console");
    return true;
  }
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const std::string host = req.get_header_value("Host");
    if (origin != "http://" + host) {
      SetError(res, 403, "requests from the page of " + origin + " are refused");
      return true;
    }
  }
  return false;
}

void WebServer::Impl::AddRoutes() {
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return RefuseForeignRequest(req, res) ? httplib::Server::HandlerResponse::Handled
                                          : httplib::Server::HandlerResponse::Unhandled;
  });
  server.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(hub->StateJson(), kJson);
  });
  server.Get("/api/events",
             [this](const httplib::Request&, httplib::Response& res) { ServeEvents(res); });
  server.Get("/api/history", [this](const httplib::Request& req, httplib::Response& res) {
    ServeHistory(req, res);
  });
  server.Post("/api/alarms/(.+)/ack",
              [this](const httplib::Request& req, httplib::Response& res) { ServeAck(req, res); });
  // Anything unrouted: a JSON error, 405 where the path is known but not the method.
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;  // a handler's own error
    for (const Route& r : Routes()) {
      if (std::regex_match(req.path, r.pattern) && req.method != r.method) {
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
  });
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

WebServer::WebServer(const WebServerOptions& options, WebHub* hub)
    : impl_(std::make_unique<Impl>(options, hub)) {
  namespace fs = std::filesystem;
  const fs::path root(options.web_root);
  if (!fs::is_regular_file(root / "public" / "index.html")) {
    throw WebError("the web console's page is not at " + (root / "public/index.html").string() +
                   " (--web-root names the folder that holds public/; --no-web runs without it)");
  }
  const fs::path uplot = root / "node_modules" / "uplot" / "dist";
  if (!fs::is_regular_file(uplot / "uPlot.iife.min.js")) {
    spdlog::warn(
        "web: uPlot is not installed at {}: the page will have no plots (run "
        "deploy/setup.sh, which runs npm ci in {})",
        uplot.string(), root.string());
  }
  httplib::Server& s = impl_->server;
  // Room for every live stream and a few ordinary requests beside them.
  const int threads = hub->max_streams() + 8;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_payload_max_length(kMaxBodyBytes);
  // SO_REUSEADDR (a restarted console gets its port back at once) but not httplib's default
  // SO_REUSEPORT, with which a second console would silently share the port with the first.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.set_mount_point("/", (root / "public").string(), {{"Cache-Control", "no-cache"}});
  s.set_mount_point("/vendor/uplot", uplot.string());
  impl_->AddRoutes();
  if (!IsLoopback(options.address)) {
    spdlog::warn(
        "web: listening on {} (beyond loopback): anyone who reaches this host can "
        "acknowledge alarms",
        options.address);
  }
  errno = 0;
  int port = options.port;
  if (port == 0) {
    port = s.bind_to_any_port(options.address);
  } else if (!s.bind_to_port(options.address, port)) {
    port = -1;
  }
  if (port <= 0) {
    const std::string why = errno != 0 ? std::strerror(errno) : "bind failed";
    throw WebError("web: cannot listen on " + options.address + ":" + std::to_string(options.port) +
                   " (" + why + "); choose another --http-port or --http-address, or --no-web");
  }
  impl_->port = port;
  impl_->thread = std::thread([impl = impl_.get()] {
    impl->server.listen_after_bind();
    impl->listener_done.set_value();
  });
  // httplib's stop() does nothing until the listening thread has entered its accept loop
  // (is_running()): a server destroyed before that would block in accept() for ever. Return
  // only once it runs, so that the destructor's stop() always reaches it.
  const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
  while (!impl_->server.is_running()) {
    if (impl_->listener_finished.wait_for(std::chrono::milliseconds(1)) ==
        std::future_status::ready) {
      impl_->thread.join();
      throw WebError("web: the server on " + url() + " stopped as soon as it started");
    }
    if (std::chrono::steady_clock::now() > deadline) {
      // Not running after kStartTimeout: stop it the way the destructor would, then fail.
      StopListener();
      throw WebError("web: the server on " + url() + " did not start within " +
                     std::to_string(kStartTimeout.count()) + " ms");
    }
  }
}

void WebServer::StopListener() {
  // stop() again until the thread is out: harmless once stopped, and it closes the race with
  // a listener that was only about to run.
  do {
    impl_->server.stop();
  } while (impl_->listener_finished.wait_for(std::chrono::milliseconds(10)) !=
           std::future_status::ready);
  impl_->thread.join();
}

WebServer::~WebServer() {
  impl_->hub->CloseAll();
  StopListener();
}

int WebServer::port() const { return impl_->port; }

std::string WebServer::url() const {
  const std::string& a = impl_->options.address;
  const std::string host = a.find(':') != std::string::npos ? "[" + a + "]" : a;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace fdi::services

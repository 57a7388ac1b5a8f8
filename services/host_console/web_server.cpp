#include "web_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netdb.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "fdi/common/error.hpp"
#include "fdi/services/alarm_id.hpp"
#include "host_console_app.hpp"
#include "tls_files.hpp"
#include "web_json.hpp"

namespace fdi::services {

namespace {

constexpr char kJson[] = "application/json";
constexpr std::size_t kMaxBodyBytes = 64 * 1024;
constexpr auto kAckTimeout = std::chrono::milliseconds(3000);
constexpr std::chrono::milliseconds kStartTimeout(5000);
constexpr int kListenBacklog = 256;
constexpr char kSessionCookie[] = "fdi_session";
// What a login page needs before there is a session.
const std::set<std::string> kPublicPaths{"/login.html", "/login.js", "/style.css", "/api/login"};

// The API's routes and their one method each (a known path with another method is a 405).
struct Route {
  const char* method;
  std::regex pattern;
};
const std::vector<Route>& Routes() {
  static const std::vector<Route> routes{{"GET", std::regex("/api/state")},
                                         {"GET", std::regex("/api/events")},
                                         {"GET", std::regex("/api/fleet")},
                                         {"GET", std::regex("/api/history")},
                                         {"POST", std::regex("/api/alarms/(.+)/ack")},
                                         {"POST", std::regex("/api/login")},
                                         {"POST", std::regex("/api/logout")},
                                         {"GET", std::regex("/api/session")}};
  return routes;
}

// Whether `path` is one of the API's routes (their handlers check their own parts).
bool IsRoute(const std::string& path) {
  return std::any_of(Routes().begin(), Routes().end(),
                     [&](const Route& r) { return std::regex_match(path, r.pattern); });
}

// Whether `text` is 1 to `max_size` decimal digits and nothing else (no sign, no space).
bool IsDigits(const std::string& text, std::size_t max_size) {
  return !text.empty() && text.size() <= max_size &&
         std::all_of(text.begin(), text.end(),
                     [](unsigned char c) { return c >= '0' && c <= '9'; });
}

void SetError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(ErrorJson(status, message), kJson);
}

// The `platoon` query of /api/state and /api/events (the only one they take): `*platoon` set
// from it, or left empty without one. False (and a 400 set) for another parameter or a value
// that is not a platoon id (0 .. 2^32 - 1).
bool ReadPlatoonQuery(const httplib::Request& req, httplib::Response& res,
                      std::optional<std::uint32_t>* platoon) {
  for (const auto& [name, value] : req.params) {
    if (name != "platoon") {
      SetError(res, 400, "unknown query parameter '" + name.substr(0, 64) + "' (platoon)");
      return false;
    }
  }
  if (!req.has_param("platoon")) return true;
  const std::string text = req.get_param_value("platoon");
  if (!IsDigits(text, 10) || std::stoull(text) > std::numeric_limits<std::uint32_t>::max()) {
    SetError(res, 400,
             "platoon '" + text.substr(0, 32) + "': expected a platoon id, an integer in 0.." +
                 std::to_string(std::numeric_limits<std::uint32_t>::max()));
    return false;
  }
  *platoon = static_cast<std::uint32_t>(std::stoull(text));
  return true;
}

// The operator named in an acknowledgement's body ({"operator": "..."}, optional).
std::optional<std::string> OperatorOf(const std::string& body) {
  if (body.empty()) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::invalid_argument(
        "the body is not a JSON object (expected {\"operator\": \"name\"})");
  }
  if (!j.contains("operator")) return std::nullopt;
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

// Whether a request carries a body (a length, or chunks).
bool HasBody(const httplib::Request& req) {
  const std::string length = req.get_header_value("Content-Length");
  return (!length.empty() && length != "0") || req.has_header("Transfer-Encoding");
}

// The value of cookie `name` in the request's Cookie headers, or "".
std::string CookieOf(const httplib::Request& req, const std::string& name) {
  const auto range = req.headers.equal_range("Cookie");
  for (auto it = range.first; it != range.second; ++it) {
    std::stringstream in(it->second);
    for (std::string pair; std::getline(in, pair, ';');) {
      const auto start = pair.find_first_not_of(' ');
      if (start == std::string::npos) continue;
      const auto eq = pair.find('=', start);
      if (eq != std::string::npos && pair.compare(start, eq - start, name) == 0) {
        return pair.substr(eq + 1);
      }
    }
  }
  return "";
}

// The session cookie: not readable by the page's scripts, sent over HTTPS only (and to the
// loopback's http://, which browsers count as secure), never with another site's requests.
std::string SessionCookie(const std::string& value, bool clear) {
  return std::string(kSessionCookie) + "=" + value + "; HttpOnly; Secure; SameSite=Strict; Path=/" +
         (clear ? "; Max-Age=0" : "");
}

// What a request's framing gets wrong, or "" (issue #13). httplib reads Content-Length with
// strtoull, so "abc" was a body of 0 bytes and "-1" one of 2^64 - 1: a length must be one
// decimal number, the same in every Content-Length header, and not beside a Transfer-Encoding
// (two framings of one body are how requests are smuggled). A refused request's body cannot be
// told from the next request: its connection is closed.
std::string MalformedFraming(const httplib::Request& req) {
  std::optional<std::string> length;
  const auto range = req.headers.equal_range("Content-Length");
  for (auto it = range.first; it != range.second; ++it) {
    const std::string& v = it->second;
    if (!IsDigits(v, 18)) {
      std::string shown = v.substr(0, 32);
      for (char& ch : shown) {
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
      }
      return "malformed Content-Length '" + shown +
             "': expected the body's size in bytes, in digits";
    }
    if (length && *length != v) return "two different Content-Length headers";
    length = v;
  }
  if (length && req.has_header("Transfer-Encoding")) {
    return "a request with both Content-Length and Transfer-Encoding";
  }
  return "";
}

// What makes a path one that no page may be served for, or "" (issue #13). httplib decodes
// the path before looking for the file and opens the file by its C string, so
// /index.html%00.js was index.html, served as JavaScript; `..` may not climb out of the web
// root, but no page needs it either.
std::string MalformedPath(const std::string& path) {
  for (unsigned char c : path) {
    if (c < 0x20 || c == 0x7f) return "a path with a control character (such as %00)";
  }
  if (path.find('\\') != std::string::npos) return "a path with '\\'";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (path.compare(start, end - start, "..") == 0) return "a path with a '..' segment";
    start = end + 1;
  }
  return "";
}

// ---- Connections (issue #13): slow or idle clients cannot hold every worker ----
//
// httplib gives a connection a worker thread for as long as it lasts, and reads a request
// with a timeout per read(): a client that sends a byte every few seconds (slowloris), or
// keeps a connection open and silent, holds its worker as long as it likes. Fifty of them
// took every worker of the pool and /api/state waited 8 s (idle) to 40 s (byte by byte).
// GuardedServer serves each connection itself (httplib's own process_request for each
// request): a request must arrive whole within WebLimits::request_timeout, and a client
// address holds at most WebLimits::connections_per_address connections.

using SteadyClock = std::chrono::steady_clock;

// Set by the logger (the last thing httplib does for an answer) when the answer said
// `Connection: close`, which httplib itself does not act on: the connection ends after it.
thread_local bool t_answer_closes = false;

// Waits until `fd` has `events` (POLLIN, POLLOUT), `deadline` passes or `stopping()`; polls in
// slices so that a stopping server is noticed within 100 ms.
bool WaitFor(int fd, short events, SteadyClock::time_point deadline,
             const std::function<bool()>& stopping) {
  for (;;) {
    if (stopping && stopping()) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 100)));
    if (n > 0) return true;  // ready, or an error or hang-up the next call reports
    if (n < 0 && errno != EINTR) return false;
  }
}

std::string NumericAddress(const sockaddr_storage& addr, socklen_t len, int* port) {
  if (port != nullptr) {
    *port = addr.ss_family == AF_INET
                ? ntohs(reinterpret_cast<const sockaddr_in*>(&addr)->sin_port)
                : ntohs(reinterpret_cast<const sockaddr_in6*>(&addr)->sin6_port);
  }
  std::array<char, NI_MAXHOST> host{};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&addr), len, host.data(), host.size(), nullptr,
                  0, NI_NUMERICHOST) != 0) {
    return "";
  }
  return host.data();
}

std::string PeerAddress(int fd, int* port = nullptr) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "";
  return NumericAddress(addr, len, port);
}

// A connection's bytes (plain, or TLS over it), the socket non-blocking: every read of the
// request being read ends at the read deadline, every write after the write timeout.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(int fd, SSL* ssl, std::function<bool()> stopping,
                   std::chrono::milliseconds write_timeout)
      : fd_(fd), ssl_(ssl), stopping_(std::move(stopping)), write_timeout_(write_timeout) {}

  void set_read_deadline(SteadyClock::time_point deadline) { read_deadline_ = deadline; }

  // Whether bytes are here, or come before the read deadline.
  bool is_readable() const override {
    return Buffered() || WaitFor(fd_, POLLIN, read_deadline_, stopping_);
  }

  // As httplib's streams: writable within the write timeout, and the peer still there (an
  // event stream learns so that its page has gone).
  bool is_writable() const override {
    if (!WaitFor(fd_, POLLOUT, SteadyClock::now() + write_timeout_, stopping_)) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return true;
    char byte;
    return ::recv(fd_, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
  }

  ssize_t read(char* ptr, size_t size) override {
    if (offset_ >= filled_) {
      const ssize_t n = Fill();
      if (n <= 0) return n;
    }
    const std::size_t n = std::min(size, filled_ - offset_);
    std::memcpy(ptr, buffer_.data() + offset_, n);
    offset_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    const auto deadline = SteadyClock::now() + write_timeout_;
    for (;;) {
      short wait_for = POLLOUT;
      if (ssl_ != nullptr) {
        ERR_clear_error();
        const int n = SSL_write(ssl_, ptr, static_cast<int>(std::min<size_t>(size, INT_MAX)));
        if (n > 0) return n;
        const int err = SSL_get_error(ssl_, n);
        if (err == SSL_ERROR_WANT_READ) {
          wait_for = POLLIN;
        } else if (err != SSL_ERROR_WANT_WRITE) {
          return -1;
        }
      } else {
        const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
        if (n >= 0) return n;
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
      }
      if (!WaitFor(fd_, wait_for, deadline, stopping_)) return -1;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = PeerAddress(fd_, &port);
  }

  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
      ip = NumericAddress(addr, len, &port);
    }
  }

  socket_t socket() const override { return fd_; }

 private:
  bool Buffered() const { return offset_ < filled_ || (ssl_ != nullptr && SSL_pending(ssl_) > 0); }

  // Reads what has arrived into the buffer, waiting no later than the read deadline (a
  // request still arriving then is too slow, however it trickles in): bytes, 0 at the end of
  // the connection, -1 on an error or at the deadline.
  ssize_t Fill() {
    for (;;) {
      if (SteadyClock::now() >= read_deadline_) return -1;
      short wait_for = POLLIN;
      ssize_t n = -1;
      if (ssl_ != nullptr) {
        ERR_clear_error();
        const int got = SSL_read(ssl_, buffer_.data(), static_cast<int>(buffer_.size()));
        if (got > 0) {
          n = got;
        } else {
          const int err = SSL_get_error(ssl_, got);
          if (err == SSL_ERROR_ZERO_RETURN) return 0;
          if (err == SSL_ERROR_WANT_WRITE) {
            wait_for = POLLOUT;
          } else if (err != SSL_ERROR_WANT_READ) {
            return -1;
          }
        }
      } else {
        n = ::recv(fd_, buffer_.data(), buffer_.size(), 0);
        if (n == 0) return 0;
        if (n < 0 && errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) return -1;
      }
      if (n > 0) {
        offset_ = 0;
        filled_ = static_cast<std::size_t>(n);
        return n;
      }
      if (!WaitFor(fd_, wait_for, read_deadline_, stopping_)) return -1;
    }
  }

  int fd_;
  SSL* ssl_;
  std::function<bool()> stopping_;
  std::chrono::milliseconds write_timeout_;
  SteadyClock::time_point read_deadline_{};
  std::array<char, 4096> buffer_{};
  std::size_t offset_ = 0, filled_ = 0;
};

// httplib::ThreadPool's work, its threads made as connections need them (up to `max`) rather
// than all at start: a console that serves one page holds a few threads, not 80.
class GrowingThreadPool final : public httplib::TaskQueue {
 public:
  explicit GrowingThreadPool(std::size_t max) : max_(max) {}

  void enqueue(std::function<void()> fn) override {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(fn));
    if (jobs_.size() > idle_ && threads_.size() < max_) {
      threads_.emplace_back([this] { Work(); });
    } else {
      wake_.notify_one();
    }
  }

  // After the accept loop: no more enqueue(). The jobs queued are still run.
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      shutdown_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ++idle_;
      wake_.wait(lock, [this] { return shutdown_ || !jobs_.empty(); });
      --idle_;
      if (jobs_.empty()) return;
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      job();
      lock.lock();
    }
  }

  const std::size_t max_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;  // threads waiting for a job
  bool shutdown_ = false;
};

// The bytes of one connection in memory (WebServer::ServeBytes): reads take `input`, writes
// append to `output`; no socket, no deadline (every byte is already there).
class MemoryStream final : public httplib::Stream {
 public:
  MemoryStream(const std::string& input, std::string remote_addr, int local_port)
      : input_(input), remote_addr_(std::move(remote_addr)), local_port_(local_port) {}

  bool is_readable() const override { return offset_ < input_.size(); }
  bool is_writable() const override { return true; }

  ssize_t read(char* ptr, size_t size) override {
    const std::size_t n = std::min(size, input_.size() - offset_);
    std::memcpy(ptr, input_.data() + offset_, n);
    offset_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    output_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = remote_addr_;
    port = 40000;
  }

  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = local_port_;
  }

  socket_t socket() const override { return INVALID_SOCKET; }

  std::string& output() { return output_; }

 private:
  const std::string& input_;
  std::size_t offset_ = 0;
  std::string output_;
  std::string remote_addr_;
  int local_port_;
};

// What WebServer::ServeBytes needs of a GuardedServer, whichever its base.
class InMemoryServing {
 public:
  virtual ~InMemoryServing() = default;
  virtual std::string ServeBytes(const std::string& bytes, const std::string& remote_addr,
                                 int local_port) = 0;
};

bool IsLoopbackPeer(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address == "::ffff:127.0.0.1";
}

// httplib::Server or httplib::SSLServer, its connections served under WebLimits.
template <class Base>
class GuardedServer final : public Base, public InMemoryServing {
 public:
  template <class... Args>
  explicit GuardedServer(const WebLimits& limits, Args&&... args)
      : Base(std::forward<Args>(args)...), limits_(limits) {}

  // The loop of process_and_close_socket over bytes in memory (no TLS, no deadlines).
  std::string ServeBytes(const std::string& bytes, const std::string& remote_addr,
                         int local_port) override {
    MemoryStream stream(bytes, remote_addr, local_port);
    for (int left = std::max(1, limits_.keep_alive_requests); left > 0; --left) {
      if (!stream.is_readable()) break;
      bool closed = false;
      t_answer_closes = false;
      const bool ret = this->process_request(stream, left == 1, closed,
                                             [](httplib::Request& req) { req.ssl = nullptr; });
      if (!ret || closed || t_answer_closes) break;
    }
    return std::move(stream.output());
  }

 private:
  static constexpr bool kTls = std::is_same_v<Base, httplib::SSLServer>;

  // Takes a place for `address` among its connections; false if it has all it may have.
  bool TakePlace(const std::string& address) {
    if (limits_.connections_per_address <= 0 || address.empty() || IsLoopbackPeer(address)) {
      return true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    int& open = connections_[address];
    if (open >= limits_.connections_per_address) {
      if (SteadyClock::now() >= next_warning_) {
        spdlog::warn(
            "web: {} has {} connections open, the most one client address may have: "
            "refusing more (warned at most every 10 s)",
            address, open);
        next_warning_ = SteadyClock::now() + std::chrono::seconds(10);
      }
      return false;
    }
    ++open;
    return true;
  }

  void GivePlace(const std::string& address) {
    if (limits_.connections_per_address <= 0 || address.empty() || IsLoopbackPeer(address)) {
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = connections_.find(address);
    if (it != connections_.end() && --it->second <= 0) connections_.erase(it);
  }

  bool process_and_close_socket(socket_t sock) override {
    const std::string address = PeerAddress(sock);
    bool ret = false;
    if (TakePlace(address)) {
      ::fcntl(sock, F_SETFL, ::fcntl(sock, F_GETFL) | O_NONBLOCK);
      const auto stopping = [this] { return this->svr_sock_ == INVALID_SOCKET; };
      auto deadline = SteadyClock::now() + limits_.request_timeout;
      SSL* ssl = nullptr;
      bool ready = true;
      if constexpr (kTls) ready = (ssl = Handshake(sock, deadline, stopping)) != nullptr;
      if (ready) {
        ConnectionStream stream(sock, ssl, stopping, limits_.write_timeout);
        for (int left = std::max(1, limits_.keep_alive_requests); left > 0; --left) {
          stream.set_read_deadline(deadline);
          if (!stream.is_readable()) break;  // no request began in time
          bool closed = false;
          t_answer_closes = false;
          ret = this->process_request(stream, left == 1, closed,
                                      [ssl](httplib::Request& req) { req.ssl = ssl; });
          if (!ret || closed || t_answer_closes) break;
          deadline = SteadyClock::now() + limits_.request_timeout;
        }
      }
      if (ssl != nullptr) {
        if (ret) SSL_shutdown(ssl);
        SSL_free(ssl);
        ERR_clear_error();
      }
      GivePlace(address);
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ret;
  }

  // The TLS handshake, by `deadline` (a client that never finishes one holds no worker).
  SSL* Handshake(int fd, SteadyClock::time_point deadline, const std::function<bool()>& stopping) {
    SSL* ssl = nullptr;
    if constexpr (kTls) ssl = SSL_new(this->ssl_context());
    if (ssl == nullptr || SSL_set_fd(ssl, fd) != 1) {
      SSL_free(ssl);
      return nullptr;
    }
    for (;;) {
      ERR_clear_error();
      const int r = SSL_accept(ssl);
      if (r == 1) return ssl;
      const int err = SSL_get_error(ssl, r);
      const short wait_for = err == SSL_ERROR_WANT_READ    ? POLLIN
                             : err == SSL_ERROR_WANT_WRITE ? POLLOUT
                                                           : 0;
      if (wait_for == 0 || !WaitFor(fd, wait_for, deadline, stopping)) break;
    }
    SSL_free(ssl);
    ERR_clear_error();
    return nullptr;
  }

  WebLimits limits_;
  std::mutex mutex_;
  std::map<std::string, int> connections_;  // open connections per client address
  SteadyClock::time_point next_warning_{};
};

}  // namespace

bool IsLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) {
    return (ntohl(v4.s_addr) >> 24) == 127;  // 127.0.0.0/8
  }
  in6_addr v6{};
  return inet_pton(AF_INET6, address.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

void CheckWebExposure(const WebServerOptions& o) {
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    throw InvalidArgument(o.tls_cert.empty() ? "--tls-key needs --tls-cert (the certificate)"
                                             : "--tls-cert needs --tls-key (its private key)");
  }
  if (IsLoopbackAddress(o.address)) return;
  std::vector<std::string> missing;
  if (o.tls_cert.empty()) missing.push_back("TLS (--tls-cert FILE --tls-key FILE)");
  if (o.users_file.empty()) missing.push_back("a login (--users FILE, see host_console user add)");
  if (missing.empty()) return;
  std::string what = missing[0];
  if (missing.size() > 1) what += " and " + missing[1];
  throw InvalidArgument("--http-address " + o.address +
                        " is beyond loopback, where the web console needs TLS and a login; "
                        "missing: " +
                        what);
}

struct WebServer::Impl {
  WebServerOptions options;
  WebHub* hub;
  std::unique_ptr<httplib::Server> server_ptr;
  httplib::Server& server;
  std::unique_ptr<WebLogin> login;  // null: no login (loopback without --users)
  AlarmStore history;
  std::mutex history_mutex;
  std::thread thread;
  // Set by the listening thread once listen_after_bind() has returned.
  std::promise<void> listener_done;
  std::future<void> listener_finished = listener_done.get_future();
  int port = 0;

  Impl(const WebServerOptions& o, WebHub* h)
      : options(o),
        hub(h),
        server_ptr(MakeServer(o)),
        server(*server_ptr),
        history(o.db, /*read_only=*/true) {
    if (!o.users_file.empty()) login = std::make_unique<WebLogin>(o.users_file, o.login);
  }
  static std::unique_ptr<httplib::Server> MakeServer(const WebServerOptions& o);
  void AddRoutes();
  /// The operator of the request's session, if it has a live one.
  std::optional<std::string> SessionUser(const httplib::Request& req);
  /// With a login: answers 401 (a 303 to the login page for the page itself) and returns true
  /// for a request without a live session, unless it is for the login page.
  bool RefuseWithoutSession(const httplib::Request& req, httplib::Response& res);
  void ServeLogin(const httplib::Request& req, httplib::Response& res);
  void ServeLogout(const httplib::Request& req, httplib::Response& res);
  void ServeSession(const httplib::Request& req, httplib::Response& res);
  void ServeEvents(const httplib::Request& req, httplib::Response& res);
  void ServeHistory(const httplib::Request& req, httplib::Response& res);
  void ServeAck(const httplib::Request& req, httplib::Response& res);
  /// Answers 403 (and returns true) for a request another site's page may have sent.
  bool RefuseForeignRequest(const httplib::Request& req, httplib::Response& res);
};

void WebServer::Impl::ServeEvents(const httplib::Request& req, httplib::Response& res) {
  std::optional<std::uint32_t> platoon;
  if (!ReadPlatoonQuery(req, res, &platoon)) return;
  std::shared_ptr<EventStream> stream = hub->OpenStream(platoon);
  if (!stream) {
    SetError(res, 503, "too many live streams are open; close a console tab");
    return;
  }
  res.set_header("Cache-Control", "no-cache");
  // With a login, the stream lasts as long as its session: it ends within a second of a
  // logout or of its account's removal (the page reconnects, gets 401 and goes to the login).
  // An open stream counts as use of the session (an open console page does not expire).
  WebLogin* session_login = login.get();
  const std::string token = login ? CookieOf(req, kSessionCookie) : "";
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
  // At most kMaxHistoryRows a request (a larger limit is refused), newest first.
  const std::int64_t limit = q.limit.value_or(kMaxHistoryRows);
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
  std::optional<std::string> named;
  try {
    named = OperatorOf(req.body);
  } catch (const std::invalid_argument& e) {
    SetError(res, 400, e.what());
    return;
  }
  std::string operator_name = named.value_or("web");
  if (login) {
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
  const HttpReply reply = hub->RequestAck(id, operator_name, kAckTimeout);
  res.status = reply.status;
  res.set_content(reply.body, kJson);
}

std::optional<std::string> WebServer::Impl::SessionUser(const httplib::Request& req) {
  const std::string token = CookieOf(req, kSessionCookie);
  if (!login || token.empty()) return std::nullopt;
  return login->SessionUser(token);
}

bool WebServer::Impl::RefuseWithoutSession(const httplib::Request& req, httplib::Response& res) {
  if (!login || kPublicPaths.count(req.path) > 0 || SessionUser(req)) return false;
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

void WebServer::Impl::ServeLogin(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  if (!login) {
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
  const WebLogin::Result r = login->Login(user, j["password"].get<std::string>(), req.remote_addr);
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
  if (!old.empty()) login->Logout(old);
  spdlog::info("web: '{}' logged in from {}", user, req.remote_addr);
  res.set_header("Set-Cookie", SessionCookie(r.token, false));
  const nlohmann::json answer{
      {"login", true}, {"user", user}, {"idle_timeout_s", login->options().session_idle.count()}};
  res.set_content(answer.dump(), kJson);
}

void WebServer::Impl::ServeLogout(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  if (!login) {
    SetError(res, 404, "this console has no login (it was started without --users)");
    return;
  }
  const std::optional<std::string> user = SessionUser(req);
  login->Logout(CookieOf(req, kSessionCookie));
  if (user) spdlog::info("web: '{}' logged out", *user);
  res.set_header("Set-Cookie", SessionCookie("", true));
  res.set_content(R"({"login":true,"user":null})", kJson);
}

void WebServer::Impl::ServeSession(const httplib::Request& req, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  nlohmann::json answer{{"login", login != nullptr}, {"user", nullptr}};
  if (login) {
    const std::optional<std::string> user = SessionUser(req);
    if (!user) {  // the gate lets no such request through; a session that just ended
      SetError(res, 401, "log in first: no live session");
      return;
    }
    answer["user"] = *user;
    answer["idle_timeout_s"] = login->options().session_idle.count();
  }
  res.set_content(answer.dump(), kJson);
}

bool WebServer::Impl::RefuseForeignRequest(const httplib::Request& req, httplib::Response& res) {
  // On loopback only this host's own names are served (a DNS-rebinding page names another),
  // and a request sent by another origin's page is refused.
  const std::string port = std::to_string(this->port);
  const std::set<std::string> hosts{"127.0.0.1:" + port, "localhost:" + port, "[::1]:" + port,
                                    options.address + ":" + port};
  if (IsLoopbackAddress(options.address) && req.has_header("Host") &&
      hosts.count(req.get_header_value("Host")) == 0) {
    SetError(res, 403, "Host '" + req.get_header_value("Host") + "' is not this console");
    return true;
  }
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const std::string host = req.get_header_value("Host");
    const std::string scheme = options.tls_cert.empty() ? "http://" : "https://";
    if (origin != scheme + host) {
      SetError(res, 403, "requests from the page of " + origin + " are refused");
      return true;
    }
  }
  return false;
}

void WebServer::Impl::AddRoutes() {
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
  auto gated = [this](void (Impl::*serve)(const httplib::Request&, httplib::Response&)) {
    return [this, serve](const httplib::Request& req, httplib::Response& res) {
      if (!RefuseWithoutSession(req, res)) (this->*serve)(req, res);
    };
  };
  server.Post("/api/login", gated(&Impl::ServeLogin));
  server.Post("/api/logout", gated(&Impl::ServeLogout));
  server.Get("/api/session", [this](const httplib::Request& req, httplib::Response& res) {
    ServeSession(req, res);
  });
  server.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
    std::optional<std::uint32_t> platoon;
    if (ReadPlatoonQuery(req, res, &platoon)) res.set_content(hub->StateJson(platoon), kJson);
  });
  server.Get("/api/fleet", [this](const httplib::Request& req, httplib::Response& res) {
    if (!req.params.empty()) {
      SetError(res, 400, "/api/fleet takes no query parameters");
      return;
    }
    res.set_content(hub->FleetJson(), kJson);
  });
  server.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    ServeEvents(req, res);
  });
  server.Get("/api/history", [this](const httplib::Request& req, httplib::Response& res) {
    ServeHistory(req, res);
  });
  server.Post("/api/alarms/(.+)/ack", gated(&Impl::ServeAck));
  // Anything unrouted: a JSON error, 405 where the path is known but not the method.
  server.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;  // a handler's own error
    // Without a session nothing is told, not even which routes exist.
    if (RefuseWithoutSession(req, res)) return;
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
    // httplib writes `Connection: close` but keeps reading; GuardedServer closes.
    if (res.get_header_value("Connection") == "close") t_answer_closes = true;
  });
}

std::unique_ptr<httplib::Server> WebServer::Impl::MakeServer(const WebServerOptions& o) {
  if (o.tls_cert.empty()) return std::make_unique<GuardedServer<httplib::Server>>(o.limits);
  const TlsCertificateInfo cert = CheckTlsFiles(o.tls_cert, o.tls_key);
  spdlog::info("web: TLS certificate {} ({}, valid until {})", o.tls_cert, cert.subject,
               cert.not_after);
  auto server = std::make_unique<GuardedServer<httplib::SSLServer>>(o.limits, [&o](SSL_CTX& ctx) {
    SSL_CTX_set_min_proto_version(&ctx, TLS1_2_VERSION);
    SSL_CTX_set_options(&ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
    SSL_CTX_set_default_passwd_cb(&ctx, [](char*, int, int, void*) { return 0; });
    return SSL_CTX_use_certificate_chain_file(&ctx, o.tls_cert.c_str()) == 1 &&
           SSL_CTX_use_PrivateKey_file(&ctx, o.tls_key.c_str(), SSL_FILETYPE_PEM) == 1 &&
           SSL_CTX_check_private_key(&ctx) == 1;
  });
  if (!server->is_valid()) {
    throw WebError("web: OpenSSL did not take " + o.tls_cert + " and " + o.tls_key +
                   " (checked before, so changed since?)");
  }
  return server;
}

namespace {
// The checks that need no server, before one is made.
const WebServerOptions& Checked(const WebServerOptions& options) {
  CheckWebExposure(options);
  namespace fs = std::filesystem;
  const fs::path root(options.web_root);
  if (!fs::is_regular_file(root / "public" / "index.html")) {
    throw WebError("the web console's page is not at " + (root / "public/index.html").string() +
                   " (--web-root names the folder that holds public/; --no-web runs without it)");
  }
  return options;
}
}  // namespace

WebServer::WebServer(const WebServerOptions& options, WebHub* hub)
    : impl_(std::make_unique<Impl>(Checked(options), hub)) {
  namespace fs = std::filesystem;
  const fs::path root(options.web_root);
  const fs::path uplot = root / "node_modules" / "uplot" / "dist";
  if (!fs::is_regular_file(uplot / "uPlot.iife.min.js")) {
    spdlog::warn(
        "web: uPlot is not installed at {}: the page will have no plots (run "
        "deploy/setup.sh, which runs npm ci in {})",
        uplot.string(), root.string());
  }
  httplib::Server& s = impl_->server;
  // Room for every live stream and many ordinary requests beside them; a request's worker is
  // back within WebLimits::request_timeout whatever its client does (GuardedServer).
  const WebLimits& limits = options.limits;
  const int threads = limits.workers > 0 ? limits.workers : hub->max_streams() + 64;
  s.new_task_queue = [threads] { return new GrowingThreadPool(static_cast<size_t>(threads)); };
  // What the answers' Keep-Alive header says (GuardedServer enforces it).
  const auto seconds = [](std::chrono::milliseconds ms) {
    return static_cast<time_t>(std::max<long long>(1, (ms.count() + 999) / 1000));
  };
  s.set_keep_alive_timeout(seconds(limits.request_timeout));
  s.set_keep_alive_max_count(static_cast<size_t>(std::max(1, limits.keep_alive_requests)));
  s.set_read_timeout(seconds(limits.request_timeout));
  s.set_write_timeout(seconds(limits.write_timeout));
  s.set_payload_max_length(kMaxBodyBytes);
  // SO_REUSEADDR (a restarted console gets its port back at once) but not httplib's default
  // SO_REUSEPORT, with which a second console would silently share the port with the first.
  // The socket is kept to widen its backlog once bound.
  const auto reuse_address = [](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  };
  int listening = -1;
  s.set_socket_options([&listening, reuse_address](socket_t sock) {
    listening = sock;
    reuse_address(sock);
  });
  s.set_mount_point("/", (root / "public").string(), {{"Cache-Control", "no-cache"}});
  s.set_mount_point("/vendor/uplot", uplot.string());
  impl_->AddRoutes();
  // Every answer: no framing by another site's page (a click on a hidden Acknowledge).
  s.set_default_headers({{"X-Frame-Options", "DENY"}, {"X-Content-Type-Options", "nosniff"}});
  if (!IsLoopbackAddress(options.address)) {
    spdlog::info("web: listening on {} (beyond loopback) with TLS and a login", options.address);
  }
  if (impl_->login) {
    spdlog::info("web: login required: {} operator account(s) in {}", impl_->login->accounts(),
                 options.users_file);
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
  s.set_socket_options(reuse_address);
  // httplib listens with a backlog of 5: a burst of connections (a page's, or fifty at once)
  // had its seventh SYN dropped and retried a second later. listen() again widens it.
  if (listening >= 0) ::listen(listening, kListenBacklog);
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

std::string WebServer::ServeBytes(const std::string& bytes, const std::string& remote_addr) {
  auto* serving = dynamic_cast<InMemoryServing*>(&impl_->server);
  if (serving == nullptr) throw std::logic_error("WebServer::ServeBytes: not a GuardedServer");
  return serving->ServeBytes(bytes, remote_addr, impl_->port);
}

int WebServer::port() const { return impl_->port; }

bool WebServer::tls() const { return !impl_->options.tls_cert.empty(); }

bool WebServer::login_required() const { return impl_->login != nullptr; }

std::string WebServer::url() const {
  const std::string& a = impl_->options.address;
  const std::string host = a.find(':') != std::string::npos ? "[" + a + "]" : a;
  return (tls() ? "https://" : "http://") + host + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace fdi::services

#pragma once

// The web console's connections: its own accept loop and connection loop in front of
// httplib's request parsing and routing, so that slow or idle clients cannot keep the others
// waiting (WebLimits).
//
// Why not httplib's own listen(): httplib (0.11.4, and still 0.53) gives a connection a worker
// thread for as long as it lasts and reads a request with a timeout per read(): a client that
// sends a byte every few seconds (slowloris), or keeps a connection open and silent, holds its
// worker as long as it likes, and httplib's public settings (set_read_timeout,
// set_keep_alive_timeout, new_task_queue) bound only each read and each idle wait, never a
// whole request, nor a client address's connections. Fifty such clients took every worker and
// /api/state waited 8 s (idle) to 40 s (byte by byte). Here a request must arrive whole within
// WebLimits::request_timeout and a client address holds at most
// WebLimits::connections_per_address connections, and a connection holds a worker only while
// its request is served; each request is parsed, routed and answered by httplib (HttpRouter),
// over a stream of web_streams.hpp.

#include <httplib.h>
#include <openssl/ssl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "web_limits.hpp"
#include "web_streams.hpp"

namespace fdi::services {

/// httplib::Server as a router only: its routes, mount points and handlers answer requests
/// read from streams given to it (its own listen() is never called).
class HttpRouter final : public httplib::Server {
 public:
  /// What became of a connection after a request.
  enum class Next {
    kAnother,  ///< it may carry another request
    kClose,    ///< answered, and the connection ends (asked, said, or its last)
    kBroken,   ///< the client closed it, or it could not be read or written
  };
  /// Reads one request from `stream` and answers it, `last` saying it is the connection's
  /// last (the answer then says `Connection: close`); `ssl` is the connection's TLS, if any.
  /// kClose also when the answer said `Connection: close`, which httplib writes but does not
  /// act on (a refused request's body would be read as the next request).
  Next ServeRequest(httplib::Stream& stream, bool last, SSL* ssl);

  /// Whether answers written by a content provider (the event stream) may go on: httplib
  /// ends them once its server socket is gone (svr_sock_, which its listen() would set), so
  /// WebConnections names its own listening socket there while it serves, and none once it
  /// stops (which ends every stream at its next chunk).
  void set_serving(int listening_fd) { svr_sock_ = listening_fd; }
};

/// How many connections each client address holds at once, at most `per_address` (0: no
/// limit); the loopback addresses are not counted. Thread-safe.
class AddressQuota {
 public:
  explicit AddressQuota(int per_address) : per_address_(per_address) {}
  /// Takes a place for `address`; false if it holds all it may (warned at most every 10 s).
  bool Take(const std::string& address);
  /// Gives back a place that Take() gave.
  void Give(const std::string& address);
  /// The connections `address` holds now.
  int Held(const std::string& address) const;

 private:
  bool Counted(const std::string& address) const;
  const int per_address_;
  mutable std::mutex mutex_;
  std::map<std::string, int> held_;
  std::chrono::steady_clock::time_point next_warning_{};
};

/// Worker threads made as jobs need them (up to `max`) rather than all at start: a console
/// that serves one page holds a few threads, not 80. Jobs beyond `max` at once wait in turn.
class GrowingThreadPool {
 public:
  explicit GrowingThreadPool(std::size_t max) : max_(max == 0 ? 1 : max) {}
  ~GrowingThreadPool() { Shutdown(); }
  GrowingThreadPool(const GrowingThreadPool&) = delete;
  GrowingThreadPool& operator=(const GrowingThreadPool&) = delete;

  void Enqueue(std::function<void()> job);
  /// Runs the jobs already queued, then joins every thread; Enqueue() is not called after.
  void Shutdown();
  /// The threads made so far.
  std::size_t threads() const;

 private:
  void Work();
  const std::size_t max_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;  // threads waiting for a job
  bool shutdown_ = false;
};

/// The socket could not be bound (the OS's reason in what()).
class ListenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The listening socket and the connections of its clients under WebLimits. One thread
/// accepts and keeps the connections that wait for a request (idle between requests, in
/// their TLS handshake, or their request head still arriving); a worker is given a connection
/// only once a whole request head has arrived, and gives it back after the answer. So an
/// idle or slow client holds no worker: it holds its place in the waiting room (and its
/// address's quota) until the request is whole, or until request_timeout, when it is closed.
/// At most keep_alive_requests a connection; every write within write_timeout.
class WebConnections {
 public:
  /// Binds `address`:`port` (0: a free port), listens and starts accepting; each request is
  /// served by `router`, on `workers` threads at most (made as needed), over TLS with `tls`
  /// (null: plain). @throws ListenError.
  WebConnections(const std::string& address, int port, const WebLimits& limits, std::size_t workers,
                 SSL_CTX* tls, HttpRouter* router);
  /// Stop().
  ~WebConnections();
  WebConnections(const WebConnections&) = delete;
  WebConnections& operator=(const WebConnections&) = delete;

  int port() const { return port_; }
  /// The connections waiting for a request now.
  std::size_t waiting() const { return waiting_count_; }
  /// Stops accepting, ends every connection (a worker's within 100 ms of its next wait) and
  /// joins the threads. Idempotent.
  void Stop();

 private:
  using Waiting = std::map<int, std::unique_ptr<WebConnection>>;
  void Loop();
  void AcceptAll();
  void Admit(int fd);
  void TakeReturned();
  // Goes on with a waiting connection whose socket is ready: its handshake, its request.
  void Advance(Waiting::iterator it);
  // Closes the waiting connections past their deadline; the time to the next deadline.
  std::chrono::milliseconds Expire();
  void Watch(const WebConnection& c, int op);
  std::unique_ptr<WebConnection> Unwait(Waiting::iterator it);
  void Serve(std::unique_ptr<WebConnection> c);
  void GiveBack(std::unique_ptr<WebConnection> c);
  void Close(std::unique_ptr<WebConnection> c);

  const WebLimits limits_;
  SSL_CTX* const tls_;
  HttpRouter* const router_;
  AddressQuota quota_;
  GrowingThreadPool pool_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;   // an eventfd: connections given back, or stopping
  int epoll_fd_ = -1;  // the listening socket, wake_fd_ and the waiting connections
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  Waiting waiting_;  // by socket; the loop's thread only
  std::atomic<std::size_t> waiting_count_{0};
  std::mutex returned_mutex_;
  std::vector<std::unique_ptr<WebConnection>> returned_;  // by workers, for the loop
  std::thread loop_;
  std::once_flag stopped_;
};

/// Serves `bytes` as the requests of one connection from `remote_addr` to `local_port`
/// (keep-alive and `Connection: close` included, at most `keep_alive_requests`, but no TLS and
/// no deadlines: every byte is there) and returns what `router` writes back.
std::string ServeBytes(HttpRouter& router, const std::string& bytes, const std::string& remote_addr,
                       int local_port, int keep_alive_requests);

}  // namespace fdi::services

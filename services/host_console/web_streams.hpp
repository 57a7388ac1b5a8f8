#pragma once

// The streams that the web console's connection layer (web_connections.hpp) gives httplib to
// read a request from and write its answer to: a connection's socket (plain or TLS) under
// deadlines, bytes in memory, and a view that reads the answer's head as it is written.

#include <httplib.h>
#include <openssl/ssl.h>
#include <poll.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>

namespace fdi::services {

/// The longest request head (request line and headers) awaited before a request is served
/// anyway (httplib then refuses it: 414, or 400 for a header line over 8 kB).
inline constexpr std::size_t kMaxRequestHead = 16 * 1024;

/// One client connection of WebConnections, between its requests and during one.
struct WebConnection {
  int fd = -1;
  SSL* ssl = nullptr;       ///< its TLS, once SSL_new'd (with a TLS context)
  bool handshaken = false;  ///< the TLS handshake is done (always, without TLS)
  std::string address;      ///< the client's, numeric
  std::string pending;      ///< bytes read and not yet taken by a request
  std::size_t taken = 0;    ///< of `pending`, the bytes a request has taken
  std::chrono::steady_clock::time_point deadline;  ///< the request must be whole by then
  int requests_left = 0;    ///< requests it may still carry (WebLimits::keep_alive_requests)
  bool answered = false;    ///< its last request was answered (a TLS close_notify is due)
  short wait_for = POLLIN;  ///< what its socket must become to go on (TLS may want POLLOUT)

  /// Whether the bytes not yet taken hold a whole request head (or as much as is awaited).
  bool HasRequestHead() const;
  /// Drops the bytes taken.
  void DropTaken();
};

/// Waits until `fd` has `events` (POLLIN, POLLOUT), `deadline` passes or `*stopping` is set;
/// polls in slices so that a stopping server is noticed within 100 ms.
bool WaitFor(int fd, short events, std::chrono::steady_clock::time_point deadline,
             const std::atomic<bool>* stopping);

/// The numeric address of `fd`'s peer ("" if it has none), and its port in `*port`.
std::string PeerAddress(int fd, int* port = nullptr);

/// A connection's bytes for one request, its socket non-blocking: its pending bytes first,
/// then what arrives before the connection's deadline; every write within `write_timeout`.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(WebConnection& c, const std::atomic<bool>* stopping,
                   std::chrono::milliseconds write_timeout)
      : c_(c), stopping_(stopping), write_timeout_(write_timeout) {}

  bool is_readable() const override;
  /// As httplib's streams: writable within the write timeout, and the peer still there (an
  /// event stream learns so that its page has gone).
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return c_.fd; }

 private:
  bool Buffered() const;
  ssize_t Fill();

  WebConnection& c_;
  const std::atomic<bool>* stopping_;
  std::chrono::milliseconds write_timeout_;
};

/// Reads what has arrived on `c`'s socket (through its TLS) into c.pending without waiting:
/// bytes read (> 0), 0 if none are there yet (c.wait_for says for what to wait), -1 at the
/// end of the connection or on an error.
ssize_t ReadArrived(WebConnection& c);

/// The bytes of one connection in memory (WebServer::ServeBytes): reads take `input`, writes
/// append to output(); no socket, no deadline (every byte is already there).
class MemoryStream final : public httplib::Stream {
 public:
  MemoryStream(const std::string& input, std::string remote_addr, int local_port)
      : input_(input), remote_addr_(std::move(remote_addr)), local_port_(local_port) {}

  bool is_readable() const override { return offset_ < input_.size(); }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return INVALID_SOCKET; }

  std::string& output() { return output_; }

 private:
  const std::string& input_;
  std::size_t offset_ = 0;
  std::string output_;
  std::string remote_addr_;
  int local_port_;
};

/// One request's view of a stream that reads the head of the answer written through it, as a
/// proxy would: whether it says `Connection: close` (after a 1xx head, such as 100 Continue,
/// the answer's own head is read).
class AnswerWatchingStream final : public httplib::Stream {
 public:
  explicit AnswerWatchingStream(httplib::Stream& inner) : inner_(inner) {}

  bool closes() const { return closes_; }

  bool is_readable() const override { return inner_.is_readable(); }
  bool is_writable() const override { return inner_.is_writable(); }
  ssize_t read(char* ptr, size_t size) override { return inner_.read(ptr, size); }
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    inner_.get_remote_ip_and_port(ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    inner_.get_local_ip_and_port(ip, port);
  }
  socket_t socket() const override { return inner_.socket(); }

 private:
  void Watch(const char* ptr, size_t size);

  httplib::Stream& inner_;
  std::string head_;
  bool head_read_ = false;
  bool closes_ = false;
};

}  // namespace fdi::services

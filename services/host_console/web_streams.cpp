#include "web_streams.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <strings.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cstring>

namespace fdi::services {

namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr std::size_t kReadChunk = 4096;
// The longest answer head watched for `Connection: close` (httplib's heads are < 1 kB).
constexpr std::size_t kMaxWatchedHead = 16 * 1024;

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

}  // namespace

bool WebConnection::HasRequestHead() const {
  return pending.find("\r\n\r\n", taken) != std::string::npos ||
         pending.size() - taken >= kMaxRequestHead;
}

void WebConnection::DropTaken() {
  pending.erase(0, taken);
  taken = 0;
}

bool WaitFor(int fd, short events, SteadyClock::time_point deadline,
             const std::atomic<bool>* stopping) {
  for (;;) {
    if (stopping != nullptr && *stopping) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 100)));
    if (n > 0) return true;  // ready, or an error or hang-up the next call reports
    if (n < 0 && errno != EINTR) return false;
  }
}

std::string PeerAddress(int fd, int* port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "";
  return NumericAddress(addr, len, port);
}

ssize_t ReadArrived(WebConnection& c) {
  std::array<char, kReadChunk> buffer;
  c.wait_for = POLLIN;
  if (c.ssl != nullptr) {
    ERR_clear_error();
    const int got = SSL_read(c.ssl, buffer.data(), static_cast<int>(buffer.size()));
    if (got > 0) {
      c.pending.append(buffer.data(), static_cast<std::size_t>(got));
      return got;
    }
    switch (SSL_get_error(c.ssl, got)) {
      case SSL_ERROR_WANT_READ:
        return 0;
      case SSL_ERROR_WANT_WRITE:
        c.wait_for = POLLOUT;
        return 0;
      default:
        return -1;  // closed (SSL_ERROR_ZERO_RETURN), or broken
    }
  }
  for (;;) {
    const ssize_t n = ::recv(c.fd, buffer.data(), buffer.size(), 0);
    if (n > 0) {
      c.pending.append(buffer.data(), static_cast<std::size_t>(n));
      return n;
    }
    if (n == 0) return -1;
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : -1;
  }
}

// ---- ConnectionStream ----

bool ConnectionStream::Buffered() const {
  return c_.taken < c_.pending.size() || (c_.ssl != nullptr && SSL_pending(c_.ssl) > 0);
}

bool ConnectionStream::is_readable() const {
  return Buffered() || WaitFor(c_.fd, POLLIN, c_.deadline, stopping_);
}

bool ConnectionStream::is_writable() const {
  if (!WaitFor(c_.fd, POLLOUT, SteadyClock::now() + write_timeout_, stopping_)) return false;
  pollfd p{c_.fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return true;
  char byte;
  return ::recv(c_.fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
  if (c_.taken >= c_.pending.size()) {
    const ssize_t n = Fill();
    if (n <= 0) return n;
  }
  const std::size_t n = std::min(size, c_.pending.size() - c_.taken);
  std::memcpy(ptr, c_.pending.data() + c_.taken, n);
  c_.taken += n;
  return static_cast<ssize_t>(n);
}

// Reads what arrives, waiting no later than the connection's deadline (a request still
// arriving then is too slow, however it trickles in): bytes, or -1 at the end of the
// connection, on an error or at the deadline.
ssize_t ConnectionStream::Fill() {
  c_.DropTaken();
  for (;;) {
    if (SteadyClock::now() >= c_.deadline) return -1;
    const ssize_t n = ReadArrived(c_);
    if (n != 0) return n;
    if (!WaitFor(c_.fd, c_.wait_for, c_.deadline, stopping_)) return -1;
  }
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
  const auto deadline = SteadyClock::now() + write_timeout_;
  for (;;) {
    short wait_for = POLLOUT;
    if (c_.ssl != nullptr) {
      ERR_clear_error();
      const int n = SSL_write(c_.ssl, ptr, static_cast<int>(std::min<size_t>(size, INT_MAX)));
      if (n > 0) return n;
      const int err = SSL_get_error(c_.ssl, n);
      if (err == SSL_ERROR_WANT_READ) {
        wait_for = POLLIN;
      } else if (err != SSL_ERROR_WANT_WRITE) {
        return -1;
      }
    } else {
      const ssize_t n = ::send(c_.fd, ptr, size, MSG_NOSIGNAL);
      if (n >= 0) return n;
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    }
    if (!WaitFor(c_.fd, wait_for, deadline, stopping_)) return -1;
  }
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = PeerAddress(c_.fd, &port);
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getsockname(c_.fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    ip = NumericAddress(addr, len, &port);
  }
}

// ---- MemoryStream ----

ssize_t MemoryStream::read(char* ptr, size_t size) {
  const std::size_t n = std::min(size, input_.size() - offset_);
  std::memcpy(ptr, input_.data() + offset_, n);
  offset_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t MemoryStream::write(const char* ptr, size_t size) {
  output_.append(ptr, size);
  return static_cast<ssize_t>(size);
}

void MemoryStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = remote_addr_;
  port = 40000;
}

void MemoryStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = "127.0.0.1";
  port = local_port_;
}

// ---- AnswerWatchingStream ----

ssize_t AnswerWatchingStream::write(const char* ptr, size_t size) {
  if (!head_read_) Watch(ptr, size);
  return inner_.write(ptr, size);
}

void AnswerWatchingStream::Watch(const char* ptr, size_t size) {
  head_.append(ptr, std::min(size, kMaxWatchedHead - std::min(kMaxWatchedHead, head_.size())));
  const std::size_t end = head_.find("\r\n\r\n");
  if (end == std::string::npos) {
    head_read_ = head_.size() >= kMaxWatchedHead;
    return;
  }
  const bool interim = head_.rfind("HTTP/1.1 1", 0) == 0;
  constexpr char kName[] = "connection:";
  constexpr std::size_t kNameSize = sizeof kName - 1;
  for (std::size_t line = head_.find("\r\n"); line < end;) {
    const std::size_t start = line + 2;
    line = head_.find("\r\n", start);
    if (line - start > kNameSize && strncasecmp(head_.c_str() + start, kName, kNameSize) == 0) {
      std::string value = head_.substr(start + kNameSize, line - start - kNameSize);
      value.erase(0, value.find_first_not_of(" \t"));
      value.erase(value.find_last_not_of(" \t") + 1);
      if (strcasecmp(value.c_str(), "close") == 0) closes_ = true;
    }
  }
  if (!interim) {
    head_read_ = true;
    return;
  }
  const std::string rest = head_.substr(end + 4);  // the answer's own head follows
  head_.clear();
  if (!rest.empty()) Watch(rest.data(), rest.size());
}

}  // namespace fdi::services

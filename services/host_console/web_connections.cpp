#include "web_connections.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <spdlog/spdlog.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

namespace fdi::services {

namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr int kListenBacklog = 256;  // a burst of connections (a page's, or fifty at once)

bool IsLoopbackPeer(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address == "::ffff:127.0.0.1";
}

}  // namespace

// ---- HttpRouter ----

HttpRouter::Next HttpRouter::ServeRequest(httplib::Stream& stream, bool last, SSL* ssl) {
  AnswerWatchingStream watched(stream);
  bool closed = false;
  if (!process_request(watched, last, closed, [ssl](httplib::Request& req) { req.ssl = ssl; })) {
    return Next::kBroken;
  }
  return closed || last || watched.closes() ? Next::kClose : Next::kAnother;
}

// ---- AddressQuota ----

bool AddressQuota::Counted(const std::string& address) const {
  return per_address_ > 0 && !address.empty() && !IsLoopbackPeer(address);
}

bool AddressQuota::Take(const std::string& address) {
  if (!Counted(address)) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  int& held = held_[address];
  if (held >= per_address_) {
    if (SteadyClock::now() >= next_warning_) {
      spdlog::warn(
          "web: {} has {} connections open, the most one client address may have: "
          "refusing more (warned at most every 10 s)",
          address, held);
      next_warning_ = SteadyClock::now() + std::chrono::seconds(10);
    }
    return false;
  }
  ++held;
  return true;
}

void AddressQuota::Give(const std::string& address) {
  if (!Counted(address)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = held_.find(address);
  if (it != held_.end() && --it->second <= 0) held_.erase(it);
}

int AddressQuota::Held(const std::string& address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = held_.find(address);
  return it == held_.end() ? 0 : it->second;
}

// ---- GrowingThreadPool ----

void GrowingThreadPool::Enqueue(std::function<void()> job) {
  std::lock_guard<std::mutex> lock(mutex_);
  jobs_.push_back(std::move(job));
  if (jobs_.size() > idle_ && threads_.size() < max_) {
    threads_.emplace_back([this] { Work(); });
  } else {
    wake_.notify_one();
  }
}

void GrowingThreadPool::Shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
    threads.swap(threads_);
  }
  wake_.notify_all();
  for (std::thread& t : threads) t.join();
}

std::size_t GrowingThreadPool::threads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return threads_.size();
}

void GrowingThreadPool::Work() {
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

// ---- WebConnections ----

WebConnections::WebConnections(const std::string& address, int port, const WebLimits& limits,
                               std::size_t workers, SSL_CTX* tls, HttpRouter* router)
    : limits_(limits),
      tls_(tls),
      router_(router),
      quota_(limits.connections_per_address),
      pool_(workers) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int err = getaddrinfo(address.c_str(), std::to_string(port).c_str(), &hints, &found);
      err != 0) {
    throw ListenError(gai_strerror(err));
  }
  int error = 0;
  for (addrinfo* a = found; a != nullptr && listen_fd_ < 0; a = a->ai_next) {
    const int fd =
        ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      error = errno;
      continue;
    }
    // SO_REUSEADDR (a restarted console gets its port back at once) but not SO_REUSEPORT,
    // with which a second console would silently share the port with the first.
    const int yes = 1, no = 0;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (a->ai_family == AF_INET6) setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &no, sizeof no);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, kListenBacklog) != 0) {
      error = errno;
      ::close(fd);
      continue;
    }
    listen_fd_ = fd;
  }
  freeaddrinfo(found);
  if (listen_fd_ < 0) throw ListenError(error != 0 ? std::strerror(error) : "bind failed");
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  if (wake_fd_ < 0 || epoll_fd_ < 0) {
    const std::string why = std::strerror(errno);
    for (int fd : {listen_fd_, wake_fd_, epoll_fd_}) {
      if (fd >= 0) ::close(fd);
    }
    throw ListenError("epoll: " + why);
  }
  for (int fd : {listen_fd_, wake_fd_}) {
    epoll_event e{};
    e.events = EPOLLIN;
    e.data.fd = fd;
    epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &e);
  }
  router_->set_serving(listen_fd_);
  loop_ = std::thread([this] { Loop(); });
}

WebConnections::~WebConnections() { Stop(); }

void WebConnections::Stop() {
  std::call_once(stopped_, [this] {
    stopping_ = true;
    router_->set_serving(INVALID_SOCKET);
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
    loop_.join();      // the waiting connections closed
    pool_.Shutdown();  // every worker sees stopping_ within 100 ms
    std::vector<std::unique_ptr<WebConnection>> returned;
    {
      std::lock_guard<std::mutex> lock(returned_mutex_);
      returned.swap(returned_);
    }
    for (auto& c : returned) Close(std::move(c));
    for (int fd : {listen_fd_, wake_fd_, epoll_fd_}) ::close(fd);
  });
}

void WebConnections::Loop() {
  std::array<epoll_event, 64> events;
  std::chrono::milliseconds next_deadline(100);
  while (!stopping_) {
    const int timeout = static_cast<int>(std::clamp<long long>(next_deadline.count(), 1, 100));
    const int n = ::epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), timeout);
    if (n < 0 && errno != EINTR) {
      spdlog::error("web: epoll_wait: {}: no more connections are served", std::strerror(errno));
      break;
    }
    for (int i = 0; i < n && !stopping_; ++i) {
      const int fd = events[i].data.fd;
      if (fd == listen_fd_) {
        AcceptAll();
      } else if (fd == wake_fd_) {
        std::uint64_t count;
        [[maybe_unused]] const ssize_t got = ::read(wake_fd_, &count, sizeof count);
        TakeReturned();
      } else if (auto it = waiting_.find(fd); it != waiting_.end()) {
        Advance(it);
      }
    }
    next_deadline = Expire();
  }
  for (auto& [fd, c] : waiting_) Close(std::move(c));
  waiting_.clear();
  waiting_count_ = 0;
}

void WebConnections::AcceptAll() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd >= 0) {
      Admit(fd);
      continue;
    }
    // Out of descriptors: accept again a little later (the others may close meanwhile).
    if (errno == EMFILE || errno == ENFILE) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (errno != EINTR) return;
  }
}

void WebConnections::Admit(int fd) {
  auto c = std::make_unique<WebConnection>();
  c->fd = fd;
  c->address = PeerAddress(fd);
  if (!quota_.Take(c->address)) {
    ::shutdown(fd, SHUT_RDWR);
    ::close(fd);
    return;
  }
  // The handshake and the first request, by one deadline.
  c->deadline = SteadyClock::now() + limits_.request_timeout;
  c->requests_left = std::max(1, limits_.keep_alive_requests);
  c->handshaken = tls_ == nullptr;
  if (tls_ != nullptr && ((c->ssl = SSL_new(tls_)) == nullptr || SSL_set_fd(c->ssl, fd) != 1)) {
    Close(std::move(c));
    return;
  }
  Watch(*c, EPOLL_CTL_ADD);
  waiting_.emplace(fd, std::move(c));
  waiting_count_ = waiting_.size();
}

void WebConnections::TakeReturned() {
  std::vector<std::unique_ptr<WebConnection>> returned;
  {
    std::lock_guard<std::mutex> lock(returned_mutex_);
    returned.swap(returned_);
  }
  for (auto& c : returned) {
    const int fd = c->fd;
    Watch(*c, EPOLL_CTL_ADD);
    auto [it, added] = waiting_.emplace(fd, std::move(c));
    waiting_count_ = waiting_.size();
    // Bytes of the next request may be here already (pipelined, or held by the TLS).
    if (added) Advance(it);
  }
}

void WebConnections::Advance(Waiting::iterator it) {
  WebConnection& c = *it->second;
  const short waited = c.wait_for;
  if (!c.handshaken) {
    ERR_clear_error();
    const int r = SSL_accept(c.ssl);
    if (r == 1) {
      c.handshaken = true;
      c.wait_for = POLLIN;
    } else {
      const int err = SSL_get_error(c.ssl, r);
      if (err != SSL_ERROR_WANT_READ && err != SSL_ERROR_WANT_WRITE) {
        Close(Unwait(it));
        return;
      }
      c.wait_for = err == SSL_ERROR_WANT_READ ? POLLIN : POLLOUT;
    }
  }
  while (c.handshaken) {
    const ssize_t n = ReadArrived(c);
    if (n < 0) {
      Close(Unwait(it));
      return;
    }
    if (c.HasRequestHead()) {
      std::unique_ptr<WebConnection> ready = Unwait(it);
      pool_.Enqueue([this, raw = ready.release()] { Serve(std::unique_ptr<WebConnection>(raw)); });
      return;
    }
    if (n == 0) break;
  }
  if (c.wait_for != waited) Watch(c, EPOLL_CTL_MOD);
}

std::chrono::milliseconds WebConnections::Expire() {
  const auto now = SteadyClock::now();
  auto next = now + std::chrono::milliseconds(100);
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (it->second->deadline <= now) {
      Close(Unwait(it++));
    } else {
      next = std::min(next, it->second->deadline);
      ++it;
    }
  }
  return std::chrono::duration_cast<std::chrono::milliseconds>(next - now) +
         std::chrono::milliseconds(1);
}

void WebConnections::Watch(const WebConnection& c, int op) {
  epoll_event e{};
  e.events = c.wait_for == POLLOUT ? EPOLLOUT : EPOLLIN;
  e.data.fd = c.fd;
  epoll_ctl(epoll_fd_, op, c.fd, &e);
}

std::unique_ptr<WebConnection> WebConnections::Unwait(Waiting::iterator it) {
  std::unique_ptr<WebConnection> c = std::move(it->second);
  epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, c->fd, nullptr);
  waiting_.erase(it);
  waiting_count_ = waiting_.size();
  return c;
}

void WebConnections::Serve(std::unique_ptr<WebConnection> c) {
  ConnectionStream stream(*c, &stopping_, limits_.write_timeout);
  for (;;) {
    const HttpRouter::Next next = router_->ServeRequest(stream, c->requests_left == 1, c->ssl);
    --c->requests_left;
    c->answered = next != HttpRouter::Next::kBroken;
    if (next != HttpRouter::Next::kAnother || c->requests_left <= 0) {
      Close(std::move(c));
      return;
    }
    c->DropTaken();
    c->deadline = SteadyClock::now() + limits_.request_timeout;
    if (!c->HasRequestHead()) break;  // wait for the next one without a worker
  }
  GiveBack(std::move(c));
}

void WebConnections::GiveBack(std::unique_ptr<WebConnection> c) {
  {
    std::lock_guard<std::mutex> lock(returned_mutex_);
    if (!stopping_) {
      returned_.push_back(std::move(c));
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
      return;
    }
  }
  Close(std::move(c));
}

void WebConnections::Close(std::unique_ptr<WebConnection> c) {
  if (c->ssl != nullptr) {
    if (c->answered) SSL_shutdown(c->ssl);
    SSL_free(c->ssl);
    ERR_clear_error();
  }
  ::shutdown(c->fd, SHUT_RDWR);
  ::close(c->fd);
  quota_.Give(c->address);
}

std::string ServeBytes(HttpRouter& router, const std::string& bytes, const std::string& remote_addr,
                       int local_port, int keep_alive_requests) {
  MemoryStream stream(bytes, remote_addr, local_port);
  for (int left = std::max(1, keep_alive_requests); left > 0; --left) {
    if (!stream.is_readable() ||
        router.ServeRequest(stream, left == 1, nullptr) != HttpRouter::Next::kAnother) {
      break;
    }
  }
  return std::move(stream.output());
}

}  // namespace fdi::services

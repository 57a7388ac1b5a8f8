#include "web_login.hpp"

#include <openssl/evp.h>
#include <openssl/rand.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <algorithm>
#include <stdexcept>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {

std::string Hex(const unsigned char* data, std::size_t n) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    out += kDigits[data[i] >> 4];
    out += kDigits[data[i] & 0xf];
  }
  return out;
}

std::string Sha256Hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &n, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  }
  return Hex(digest, n);
}

// What tells that the accounts file changed: its mtime and ctime (ns: a chmod changes only
// the ctime), size and inode (a rename over it).
std::string FileStamp(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return "";
  auto ns = [](const timespec& t) {
    return std::to_string(t.tv_sec) + "." + std::to_string(t.tv_nsec);
  };
  return ns(st.st_mtim) + "/" + ns(st.st_ctim) + "/" + std::to_string(st.st_size) + "/" +
         std::to_string(st.st_ino);
}

}  // namespace

// --- SessionStore ---

SessionStore::SessionStore(std::chrono::seconds idle, std::size_t max_sessions)
    : idle_(idle), max_sessions_(std::max<std::size_t>(1, max_sessions)) {}

void SessionStore::DropExpired(Clock::time_point now) {
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    it = now - it->second.last_used >= idle_ ? sessions_.erase(it) : std::next(it);
  }
}

std::string SessionStore::Create(const std::string& user, Clock::time_point now) {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof bytes) != 1) throw std::runtime_error("RAND_bytes failed");
  const std::string token = Hex(bytes, sizeof bytes);
  std::lock_guard<std::mutex> lock(mutex_);
  DropExpired(now);
  while (sessions_.size() >= max_sessions_) {
    const auto oldest = std::min_element(
        sessions_.begin(), sessions_.end(),
        [](const auto& a, const auto& b) { return a.second.last_used < b.second.last_used; });
    sessions_.erase(oldest);
  }
  sessions_[Sha256Hex(token)] = {user, now};
  return token;
}

std::optional<std::string> SessionStore::Find(const std::string& token, Clock::time_point now) {
  if (token.size() != 64) return std::nullopt;
  const std::string key = Sha256Hex(token);
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(key);
  if (it == sessions_.end()) return std::nullopt;
  if (now - it->second.last_used >= idle_) {
    sessions_.erase(it);
    return std::nullopt;
  }
  it->second.last_used = std::max(it->second.last_used, now);
  return it->second.user;
}

bool SessionStore::End(const std::string& token) {
  if (token.size() != 64) return false;
  const std::string key = Sha256Hex(token);
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.erase(key) > 0;
}

int SessionStore::EndUser(const std::string& user) {
  std::lock_guard<std::mutex> lock(mutex_);
  int ended = 0;
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    if (it->second.user == user) {
      it = sessions_.erase(it);
      ++ended;
    } else {
      ++it;
    }
  }
  return ended;
}

std::size_t SessionStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.size();
}

// --- LoginThrottle ---

LoginThrottle::LoginThrottle(const WebLoginOptions& options) : options_(options) {}

std::chrono::seconds LoginThrottle::Remaining(const std::string& key, Clock::time_point now) const {
  const auto it = records_.find(key);
  if (it == records_.end() || now >= it->second.locked_until) return std::chrono::seconds(0);
  // Rounded up: a client that waits Retry-After seconds is taken again.
  return std::chrono::ceil<std::chrono::seconds>(it->second.locked_until - now);
}

std::chrono::seconds LoginThrottle::RetryAfter(const std::string& user, const std::string& address,
                                               Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::max(Remaining("user:" + user, now), Remaining("addr:" + address, now));
}

void LoginThrottle::Fail(const std::string& key, Clock::time_point now) {
  Record& r = records_[key];
  while (!r.failures.empty() && now - r.failures.front() >= options_.failure_window) {
    r.failures.pop_front();
  }
  r.failures.push_back(now);
  if (static_cast<int>(r.failures.size()) >= options_.max_failures) {
    r.locked_until = now + options_.lockout;
    r.failures.clear();
  }
}

void LoginThrottle::Failed(const std::string& user, const std::string& address,
                           Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Records with nothing left to say go, so that guessed names cannot grow the map for ever.
  if (records_.size() > 10000) {
    for (auto it = records_.begin(); it != records_.end();) {
      const bool stale = now >= it->second.locked_until &&
                         (it->second.failures.empty() ||
                          now - it->second.failures.back() >= options_.failure_window);
      it = stale ? records_.erase(it) : std::next(it);
    }
  }
  Fail("user:" + user, now);
  Fail("addr:" + address, now);
}

void LoginThrottle::Succeeded(const std::string& user) {
  std::lock_guard<std::mutex> lock(mutex_);
  records_.erase("user:" + user);
}

// --- WebLogin ---

WebLogin::WebLogin(std::string users_file, const WebLoginOptions& options,
                   std::function<Clock::time_point()> clock)
    : users_file_(std::move(users_file)),
      options_(options),
      clock_(std::move(clock)),
      sessions_(options.session_idle, options.max_sessions),
      throttle_(options),
      accounts_(OperatorAccounts::Load(users_file_)),
      file_stamp_(FileStamp(users_file_)),
      checked_(clock_()) {}

void WebLogin::ReloadIfChanged() {
  const Clock::time_point now = clock_();
  std::vector<std::string> removed;
  {
    std::lock_guard<std::mutex> lock(accounts_mutex_);
    if (now - checked_ < std::chrono::seconds(1)) return;
    checked_ = now;
    const std::string stamp = FileStamp(users_file_);
    if (stamp == file_stamp_) return;
    file_stamp_ = stamp;
    try {
      OperatorAccounts fresh = OperatorAccounts::Load(users_file_);
      for (const std::string& name : accounts_.Names()) {
        if (!fresh.Contains(name)) removed.push_back(name);
      }
      accounts_ = std::move(fresh);
      spdlog::info("web: {} operator account(s) in {} (read again)", accounts_.size(), users_file_);
    } catch (const InvalidArgument& e) {
      spdlog::error("web: {} (the accounts read before stay in use)", e.what());
    }
  }
  for (const std::string& name : removed) {
    const int ended = sessions_.EndUser(name);
    spdlog::info("web: account '{}' removed: {} session(s) ended", name, ended);
  }
}

WebLogin::Result WebLogin::Login(const std::string& name, const std::string& password,
                                 const std::string& address) {
  ReloadIfChanged();
  // A name no account can have is counted against the address only (as ""), so that made-up
  // long names cannot fill the throttle's memory.
  bool valid = true;
  try {
    CheckOperatorName(name);
  } catch (const InvalidArgument&) {
    valid = false;
  }
  const std::string user = valid ? name : "";
  Result result{Result::Outcome::kRefused, "", std::chrono::seconds(0)};
  const auto wait = throttle_.RetryAfter(user, address, clock_());
  if (wait.count() > 0) {
    result.outcome = Result::Outcome::kLockedOut;
    result.retry_after = wait;
    return result;
  }
  bool ok = false;
  {
    std::lock_guard<std::mutex> verifying(verify_mutex_);
    OperatorAccounts accounts;
    {
      std::lock_guard<std::mutex> lock(accounts_mutex_);
      accounts = accounts_;
    }
    ok = accounts.Verify(name, password) && valid;
  }
  // The time after the (slow) check: what a failure counts from.
  const Clock::time_point now = clock_();
  if (!ok) {
    throttle_.Failed(user, address, now);
    return result;
  }
  throttle_.Succeeded(user);
  result.outcome = Result::Outcome::kLoggedIn;
  result.token = sessions_.Create(user, now);
  return result;
}

std::optional<std::string> WebLogin::SessionUser(const std::string& token) {
  ReloadIfChanged();
  return sessions_.Find(token, clock_());
}

bool WebLogin::Logout(const std::string& token) { return sessions_.End(token); }

std::size_t WebLogin::accounts() const {
  std::lock_guard<std::mutex> lock(accounts_mutex_);
  return accounts_.size();
}

}  // namespace fdi::services

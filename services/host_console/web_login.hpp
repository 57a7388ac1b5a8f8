#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "operator_accounts.hpp"

namespace fdi::services {

/// How the web console's login behaves. Defaults: a session ends after 8 h without a request;
/// 5 failed logins of one name, or from one client address, within 15 min refuse that name
/// (address) for 5 min; at most 1000 sessions (the least recently used goes first).
struct WebLoginOptions {
  std::chrono::seconds session_idle{8 * 3600};
  int max_failures = 5;
  std::chrono::seconds failure_window{15 * 60};
  std::chrono::seconds lockout{5 * 60};
  std::size_t max_sessions = 1000;
};

/// The logged-in sessions, in memory: a random token (32 bytes from RAND_bytes, 64 hex digits)
/// per session, which ends after `idle` without use or at End. Only a SHA-256 of each token is
/// kept. Thread-safe. Time is the caller's (`now`), so that a test can move it.
class SessionStore {
 public:
  using Clock = std::chrono::steady_clock;
  SessionStore(std::chrono::seconds idle, std::size_t max_sessions);

  /// A new session of `user`; returns its token.
  std::string Create(const std::string& user, Clock::time_point now);
  /// The user of a live session, which is then kept alive `idle` more; nullopt for an unknown,
  /// ended or expired token.
  std::optional<std::string> Find(const std::string& token, Clock::time_point now);
  /// Ends a session; false if it was not live.
  bool End(const std::string& token);
  /// Ends every session of `user` (an account removed); returns how many.
  int EndUser(const std::string& user);
  std::size_t size() const;

 private:
  struct Session {
    std::string user;
    Clock::time_point last_used;
  };
  void DropExpired(Clock::time_point now);
  std::chrono::seconds idle_;
  std::size_t max_sessions_;
  mutable std::mutex mutex_;
  std::map<std::string, Session> sessions_;  // by SHA-256 of the token (hex)
};

/// Failed logins, by user name and by client address: after `max_failures` within `window`,
/// that name (or address) is refused for `lockout`. A login that succeeds forgets its name's
/// failures, not its address's. Thread-safe; time is the caller's.
class LoginThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LoginThrottle(const WebLoginOptions& options);

  /// How long a login of `user` from `address` is refused from `now`; zero if it is not.
  std::chrono::seconds RetryAfter(const std::string& user, const std::string& address,
                                  Clock::time_point now);
  void Failed(const std::string& user, const std::string& address, Clock::time_point now);
  void Succeeded(const std::string& user);

 private:
  struct Record {
    std::deque<Clock::time_point> failures;  // within the window, oldest first
    Clock::time_point locked_until{};
  };
  void Fail(const std::string& key, Clock::time_point now);
  std::chrono::seconds Remaining(const std::string& key, Clock::time_point now) const;
  WebLoginOptions options_;
  std::mutex mutex_;
  std::map<std::string, Record> records_;  // "user:<name>", "addr:<address>"
};

/// The web console's login: the accounts of `--users FILE` (read again when the file changes,
/// at most once a second; the sessions of a removed account end), the sessions and the
/// throttle. Thread-safe; `clock` is the time source (tests pass their own).
class WebLogin {
 public:
  using Clock = std::chrono::steady_clock;
  /// Reads the accounts. @throws fdi::InvalidArgument (OperatorAccounts::Load).
  WebLogin(std::string users_file, const WebLoginOptions& options,
           std::function<Clock::time_point()> clock = Clock::now);

  struct Result {
    enum class Outcome { kLoggedIn, kRefused, kLockedOut } outcome;
    std::string token;                   ///< kLoggedIn: the new session's token
    std::chrono::seconds retry_after{};  ///< kLockedOut: how long until a login is taken again
  };
  /// A login of `user` with `password` from client `address`. kLockedOut is answered without
  /// looking at the password; kRefused the same for an unknown name and a wrong password.
  Result Login(const std::string& user, const std::string& password, const std::string& address);
  /// The user of a live session (see SessionStore::Find).
  std::optional<std::string> SessionUser(const std::string& token);
  bool Logout(const std::string& token);

  const std::string& users_file() const { return users_file_; }
  std::size_t accounts() const;
  const WebLoginOptions& options() const { return options_; }

 private:
  void ReloadIfChanged();
  std::string users_file_;
  WebLoginOptions options_;
  std::function<Clock::time_point()> clock_;
  SessionStore sessions_;
  LoginThrottle throttle_;
  mutable std::mutex accounts_mutex_;
  OperatorAccounts accounts_;
  std::string file_stamp_;  // mtime, size and inode of the file last read
  Clock::time_point checked_{};
  // One scrypt at a time (32 MiB each): a burst of logins cannot take the memory.
  std::mutex verify_mutex_;
};

}  // namespace fdi::services

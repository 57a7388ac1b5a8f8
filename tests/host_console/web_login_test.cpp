// The web console's login (services/host_console/web_login.hpp): sessions that expire when idle
// and end at logout, the lock-out after repeated failures by name and by client address, and
// the accounts file read again when it changes. Time is injected: nothing here sleeps.
#include "web_login.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <regex>
#include <set>

namespace fdi::services {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const Clock::time_point t0 = Clock::time_point() + 1000h;

TEST(SessionStore, ATokenIsRandomHexAndFindsItsUser) {
  SessionStore s(8h, 100);
  const std::string a = s.Create("alice", t0);
  const std::string b = s.Create("alice", t0);
  EXPECT_TRUE(std::regex_match(a, std::regex("[0-9a-f]{64}"))) << a;
  EXPECT_NE(a, b);
  EXPECT_EQ(s.Find(a, t0 + 1s), "alice");
  EXPECT_EQ(s.Find(b, t0 + 1s), "alice");
  EXPECT_FALSE(s.Find(std::string(64, '0'), t0));
  EXPECT_FALSE(s.Find("", t0));
  EXPECT_FALSE(s.Find(a.substr(0, 63), t0));
  EXPECT_EQ(s.size(), 2u);
}

TEST(SessionStore, ExpiresAfterIdleTimeButUseKeepsItAlive) {
  SessionStore s(8h, 100);
  const std::string used = s.Create("alice", t0);
  const std::string idle = s.Create("bob", t0);
  // alice uses hers every 7 h: live after 21 h; bob's ends at 8 h.
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(s.Find(used, t0 + k * 7h), "alice") << k;
  EXPECT_FALSE(s.Find(idle, t0 + 8h));
  EXPECT_FALSE(s.Find(idle, t0 + 7h)) << "an expired session stays ended";
  EXPECT_FALSE(s.Find(used, t0 + 21h + 8h));
}

TEST(SessionStore, LogoutAndRemovedAccountsEndSessions) {
  SessionStore s(8h, 100);
  const std::string a = s.Create("alice", t0);
  const std::string b1 = s.Create("bob", t0);
  const std::string b2 = s.Create("bob", t0);
  EXPECT_TRUE(s.End(a));
  EXPECT_FALSE(s.End(a));
  EXPECT_FALSE(s.Find(a, t0));
  EXPECT_EQ(s.EndUser("bob"), 2);
  EXPECT_FALSE(s.Find(b1, t0));
  EXPECT_FALSE(s.Find(b2, t0));
  EXPECT_EQ(s.size(), 0u);
}

TEST(SessionStore, TheLeastRecentlyUsedGoesWhenFull) {
  SessionStore s(8h, 2);
  const std::string a = s.Create("a", t0);
  const std::string b = s.Create("b", t0 + 1s);
  EXPECT_EQ(s.Find(a, t0 + 2s), "a");  // a is now the more recent
  const std::string c = s.Create("c", t0 + 3s);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.Find(a, t0 + 4s), "a");
  EXPECT_FALSE(s.Find(b, t0 + 4s));
  EXPECT_EQ(s.Find(c, t0 + 4s), "c");
}

TEST(LoginThrottle, FiveFailuresWithinTheWindowLockTheNameForTheLockout) {
  LoginThrottle t({});  // 5 in 15 min → 5 min
  for (int k = 0; k < 4; ++k) {
    t.Failed("alice", "10.0.0.1", t0 + k * 1s);
    EXPECT_EQ(t.RetryAfter("alice", "10.0.0.2", t0 + k * 1s), 0s) << k;
  }
  t.Failed("alice", "10.0.0.1", t0 + 4s);
  // From another address too: the name is locked, for 5 min from the fifth failure.
  EXPECT_EQ(t.RetryAfter("alice", "10.0.0.2", t0 + 4s), 300s);
  EXPECT_EQ(t.RetryAfter("alice", "10.0.0.2", t0 + 4s + 299500ms), 1s);  // rounded up
  EXPECT_EQ(t.RetryAfter("alice", "10.0.0.2", t0 + 4s + 300s), 0s);
  EXPECT_EQ(t.RetryAfter("bob", "10.0.0.2", t0 + 5s), 0s);
}

TEST(LoginThrottle, FailuresOlderThanTheWindowDoNotCount) {
  LoginThrottle t({});
  // One failure every 4 min: never 5 within 15 min.
  for (int k = 0; k < 20; ++k) {
    const auto now = t0 + k * 4min;
    t.Failed("alice", "10.0.0." + std::to_string(k), now);
    EXPECT_EQ(t.RetryAfter("alice", "10.0.0.99", now), 0s) << k;
  }
}

TEST(LoginThrottle, OneAddressTryingManyNamesIsLockedToo) {
  LoginThrottle t({});
  for (int k = 0; k < 5; ++k) t.Failed("user" + std::to_string(k), "10.0.0.1", t0);
  EXPECT_EQ(t.RetryAfter("fresh-name", "10.0.0.1", t0), 300s);
  EXPECT_EQ(t.RetryAfter("fresh-name", "10.0.0.2", t0), 0s);
}

TEST(LoginThrottle, ASuccessForgetsTheNamesFailures) {
  LoginThrottle t({});
  for (int k = 0; k < 4; ++k) t.Failed("alice", "10.0.0." + std::to_string(k), t0);
  t.Succeeded("alice");
  t.Failed("alice", "10.0.0.9", t0 + 1s);
  EXPECT_EQ(t.RetryAfter("alice", "10.0.0.10", t0 + 1s), 0s);
}

// A WebLogin on a real accounts file, with a clock the test moves.
class WebLoginTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = ::testing::TempDir() + "/web_login_" + std::to_string(getpid()) + ".users";
    OperatorAccounts a;
    a.Add("alice", "alice-pw", kFast);
    a.Add("bob", "bob-pw", kFast);
    a.Save(path_);
    login_ = std::make_unique<WebLogin>(path_, WebLoginOptions{}, [this] { return now_; });
  }
  void TearDown() override { std::remove(path_.c_str()); }
  static constexpr ScryptParams kFast{1u << 10, 8, 1};
  std::string path_;
  Clock::time_point now_ = t0;
  std::unique_ptr<WebLogin> login_;
};

using Outcome = WebLogin::Result::Outcome;

TEST_F(WebLoginTest, RightPasswordLogsInWrongOrUnknownIsRefusedAlike) {
  const WebLogin::Result ok = login_->Login("alice", "alice-pw", "10.0.0.1");
  ASSERT_EQ(ok.outcome, Outcome::kLoggedIn);
  EXPECT_EQ(login_->SessionUser(ok.token), "alice");
  EXPECT_EQ(login_->Login("alice", "bob-pw", "10.0.0.1").outcome, Outcome::kRefused);
  EXPECT_EQ(login_->Login("mallory", "alice-pw", "10.0.0.1").outcome, Outcome::kRefused);
  EXPECT_TRUE(login_->Logout(ok.token));
  EXPECT_FALSE(login_->SessionUser(ok.token));
}

TEST_F(WebLoginTest, LockedOutAfterFiveFailuresEvenWithTheRightPassword) {
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(login_->Login("alice", "guess" + std::to_string(k), "10.0.0.1").outcome,
              Outcome::kRefused);
    now_ += 10s;
  }
  const WebLogin::Result locked = login_->Login("alice", "alice-pw", "10.0.0.2");
  EXPECT_EQ(locked.outcome, Outcome::kLockedOut);
  EXPECT_EQ(locked.retry_after, 290s);
  // bob is not locked from another address; from the guessing one he is.
  EXPECT_EQ(login_->Login("bob", "bob-pw", "10.0.0.2").outcome, Outcome::kLoggedIn);
  EXPECT_EQ(login_->Login("bob", "bob-pw", "10.0.0.1").outcome, Outcome::kLockedOut);
  now_ += 290s;
  EXPECT_EQ(login_->Login("alice", "alice-pw", "10.0.0.2").outcome, Outcome::kLoggedIn);
}

TEST_F(WebLoginTest, SessionsExpireWhenIdle) {
  const std::string token = login_->Login("alice", "alice-pw", "10.0.0.1").token;
  now_ += 7h;
  EXPECT_EQ(login_->SessionUser(token), "alice");
  now_ += 8h;
  EXPECT_FALSE(login_->SessionUser(token));
}

TEST_F(WebLoginTest, TheAccountsFileIsReadAgainWhenItChanges) {
  const std::string bob = login_->Login("bob", "bob-pw", "10.0.0.1").token;
  OperatorAccounts a = OperatorAccounts::Load(path_);
  a.Remove("bob");
  a.Add("carol", "carol-pw", kFast);
  a.Save(path_);
  now_ += 2s;  // read again at most once a second
  EXPECT_FALSE(login_->SessionUser(bob)) << "a removed account's session ends";
  EXPECT_EQ(login_->Login("carol", "carol-pw", "10.0.0.1").outcome, Outcome::kLoggedIn);
  EXPECT_EQ(login_->Login("bob", "bob-pw", "10.0.0.1").outcome, Outcome::kRefused);
  // A file made unusable (open to others) keeps the accounts read before.
  chmod(path_.c_str(), 0644);
  now_ += 2s;
  EXPECT_EQ(login_->Login("carol", "carol-pw", "10.0.0.1").outcome, Outcome::kLoggedIn);
  EXPECT_EQ(login_->accounts(), 2u);
}

}  // namespace
}  // namespace fdi::services

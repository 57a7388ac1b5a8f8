// The web console's operator accounts (services/host_console/operator_accounts.hpp,
// user_command.hpp): scrypt hashes with their salt and parameters, the name rules, the file's
// mode, its format and its errors, and the password read from a pipe.
#include "operator_accounts.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <string>

#include "fdi/common/error.hpp"
#include "user_command.hpp"

namespace fdi::services {
namespace {

// Cheap parameters where the cost does not matter (2^10: ~1 ms); the defaults are tested too.
const ScryptParams kFast{1u << 10, 8, 1};

std::string TempFile(const std::string& name) {
  const std::string path =
      ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".users";
  std::remove(path.c_str());
  return path;
}

// The message of the fdi::InvalidArgument that `f` throws ("" and a failure if none).
template <typename F>
std::string RefusalOf(F f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no fdi::InvalidArgument";
  return "";
}

mode_t ModeOf(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(stat(path.c_str(), &st), 0);
  return st.st_mode & 07777;
}

TEST(PasswordHash, IsScryptWithItsParametersAndAFreshSalt) {
  const std::string a = HashPassword("correct horse");
  const std::string b = HashPassword("correct horse");
  // scrypt$N$r$p$salt$hash: 16-byte salt and 32-byte hash in base64.
  const std::regex format(R"(scrypt\$32768\$8\$1\$[A-Za-z0-9+/]{22}==\$[A-Za-z0-9+/]{43}=)");
  EXPECT_TRUE(std::regex_match(a, format)) << a;
  EXPECT_NE(a, b) << "two hashes of one password must differ (the salt)";
  EXPECT_NE(a.substr(0, 40), b.substr(0, 40));
  EXPECT_TRUE(VerifyPassword("correct horse", a));
  EXPECT_TRUE(VerifyPassword("correct horse", b));
  EXPECT_FALSE(VerifyPassword("correct horsE", a));
  EXPECT_FALSE(VerifyPassword("", a));
}

TEST(PasswordHash, TamperedOrMalformedHashesNeverVerify) {
  const std::string h = HashPassword("pw", kFast);
  std::string flipped = h;
  flipped[flipped.size() - 3] = flipped[flipped.size() - 3] == 'A' ? 'B' : 'A';
  EXPECT_FALSE(VerifyPassword("pw", flipped));
  EXPECT_FALSE(VerifyPassword("pw", "pw"));
  EXPECT_FALSE(VerifyPassword("pw", ""));
  EXPECT_FALSE(VerifyPassword("pw", "bcrypt" + h.substr(6)));
  // N not a power of 2, and a cost of gigabytes: refused without running scrypt.
  EXPECT_FALSE(VerifyPassword("pw", "scrypt$1000$8$1" + h.substr(h.find("$", 14))));
  EXPECT_FALSE(VerifyPassword("pw", "scrypt$1073741824$8$1" + h.substr(h.find("$", 14))));
}

TEST(PasswordHash, AnEmptyPasswordIsRefused) {
  EXPECT_NE(RefusalOf([] { HashPassword(""); }).find("empty"), std::string::npos);
  EXPECT_NE(RefusalOf([] { HashPassword(std::string(1025, 'x'), kFast); }).find("1024"),
            std::string::npos);
}

TEST(OperatorName, RulesAreCheckedWithTheReason) {
  CheckOperatorName("alice");
  CheckOperatorName(std::string(64, 'a'));
  CheckOperatorName("Élise Dupont");  // UTF-8 and spaces are fine
  EXPECT_NE(RefusalOf([] { CheckOperatorName(""); }).find("1 to 64"), std::string::npos);
  EXPECT_NE(RefusalOf([] { CheckOperatorName(std::string(65, 'a')); }).find("1 to 64"),
            std::string::npos);
  EXPECT_NE(RefusalOf([] { CheckOperatorName("a:b"); }).find("':'"), std::string::npos);
  EXPECT_NE(RefusalOf([] { CheckOperatorName("a\nb"); }).find("control"), std::string::npos);
  EXPECT_NE(RefusalOf([] { CheckOperatorName("a\x7f"); }).find("control"), std::string::npos);
}

TEST(OperatorAccounts, AddVerifyAndRemove) {
  OperatorAccounts accounts;
  accounts.Add("alice", "alice's secret", kFast);
  accounts.Add("bob", "bob's secret", kFast);
  EXPECT_TRUE(accounts.Verify("alice", "alice's secret"));
  EXPECT_FALSE(accounts.Verify("alice", "bob's secret"));
  EXPECT_FALSE(accounts.Verify("carol", "alice's secret"));
  EXPECT_EQ(accounts.Names(), (std::vector<std::string>{"alice", "bob"}));
  accounts.Remove("alice");
  EXPECT_FALSE(accounts.Verify("alice", "alice's secret"));
  EXPECT_NE(RefusalOf([&] { accounts.Remove("alice"); }).find("no operator account 'alice'"),
            std::string::npos);
}

TEST(OperatorAccounts, ADuplicateNameOrAnEmptyPasswordIsRefused) {
  OperatorAccounts accounts;
  accounts.Add("alice", "pw", kFast);
  EXPECT_NE(RefusalOf([&] { accounts.Add("alice", "other", kFast); }).find("already"),
            std::string::npos);
  EXPECT_NE(RefusalOf([&] { accounts.Add("bob", "", kFast); }).find("empty"), std::string::npos);
  EXPECT_NE(RefusalOf([&] { accounts.Add("a:b", "pw", kFast); }).find("':'"), std::string::npos);
  EXPECT_EQ(accounts.size(), 1u);
}

TEST(OperatorAccounts, SavedWithMode0600AndReadBack) {
  const std::string path = TempFile("save");
  umask(022);  // what a user's shell usually has: the file must still be 0600
  OperatorAccounts accounts;
  accounts.Add("alice", "pw1", kFast);
  accounts.Add("bob", "pw2", kFast);
  accounts.Save(path);
  EXPECT_EQ(ModeOf(path), 0600u);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("alice:scrypt$1024$8$1$", 0), 0u) << line;
  const OperatorAccounts back = OperatorAccounts::Load(path);
  EXPECT_EQ(back.Names(), (std::vector<std::string>{"alice", "bob"}));
  EXPECT_TRUE(back.Verify("bob", "pw2"));
  EXPECT_FALSE(back.Verify("bob", "pw1"));
  // A file that is someone's else to read (chmod 0640 or 0604) is refused, saying how to fix it.
  for (mode_t mode : {0640, 0604, 0660}) {
    chmod(path.c_str(), mode);
    const std::string why = RefusalOf([&] { OperatorAccounts::Load(path); });
    EXPECT_NE(why.find(path), std::string::npos) << why;
    EXPECT_NE(why.find("group or others"), std::string::npos) << why;
    EXPECT_NE(why.find("chmod 600 " + path), std::string::npos) << why;
  }
  // Saving over it gives it 0600 again.
  back.Save(path);
  EXPECT_EQ(ModeOf(path), 0600u);
  std::remove(path.c_str());
}

TEST(OperatorAccounts, AMissingOrMalformedFileIsRefusedNamingTheLine) {
  const std::string path = TempFile("malformed");
  EXPECT_NE(RefusalOf([&] { OperatorAccounts::Load(path); }).find("No such file"),
            std::string::npos);
  EXPECT_EQ(OperatorAccounts::LoadOrEmpty(path).size(), 0u);
  const std::string good = "alice:" + HashPassword("pw", kFast);
  auto write = [&](const std::string& text) {
    std::ofstream(path) << text;
    chmod(path.c_str(), 0600);
  };
  write("# operators\n\n" + good + "\n");
  EXPECT_EQ(OperatorAccounts::Load(path).size(), 1u);
  write(good + "\nbob:plaintext\n");
  std::string why = RefusalOf([&] { OperatorAccounts::Load(path); });
  EXPECT_NE(why.find(path + ":2: "), std::string::npos) << why;
  EXPECT_NE(why.find("'bob'"), std::string::npos) << why;
  write(good + "\n" + good + "\n");
  why = RefusalOf([&] { OperatorAccounts::Load(path); });
  EXPECT_NE(why.find(path + ":2: 'alice' again"), std::string::npos) << why;
  write("no separator\n");
  EXPECT_NE(RefusalOf([&] { OperatorAccounts::Load(path); }).find(path + ":1: "),
            std::string::npos);
  std::remove(path.c_str());
}

TEST(ReadNewPassword, OneLineFromAPipe) {
  auto read = [](const std::string& text) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    EXPECT_EQ(write(fds[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
    close(fds[1]);
    std::string password;
    try {
      password = ReadNewPassword(fds[0], "alice");
    } catch (...) {
      close(fds[0]);
      throw;
    }
    close(fds[0]);
    return password;
  };
  EXPECT_EQ(read("pw\n"), "pw");
  EXPECT_EQ(read("pw with spaces\r\nignored\n"), "pw with spaces");
  EXPECT_EQ(read("no newline"), "no newline");
  EXPECT_NE(RefusalOf([&] { read("\n"); }).find("empty"), std::string::npos);
  EXPECT_NE(RefusalOf([&] { read(""); }).find("empty"), std::string::npos);
}

}  // namespace
}  // namespace fdi::services

#include "user_command.hpp"

#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "fdi/common/error.hpp"
#include "fdi/services/runtime.hpp"
#include "operator_accounts.hpp"

namespace fdi::services {

namespace {

// One line from fd, without its "\n" or "\r\n"; false at end of input with nothing read.
bool ReadLine(int fd, std::string* line) {
  line->clear();
  bool any = false;
  for (char c;;) {
    const ssize_t n = read(fd, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InvalidArgument(std::string("cannot read the password: ") + std::strerror(errno));
    if (n == 0) break;
    any = true;
    if (c == '\n') break;
    *line += c;
    if (line->size() > 4096) throw InvalidArgument("the password is too long");
  }
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return any;
}

// Asks on the terminal of fd with the echo off.
std::string Ask(int fd, const std::string& prompt) {
  std::fprintf(stderr, "%s", prompt.c_str());
  std::fflush(stderr);
  termios saved{};
  const bool have = tcgetattr(fd, &saved) == 0;
  if (have) {
    termios quiet = saved;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    tcsetattr(fd, TCSAFLUSH, &quiet);
  }
  std::string line;
  try {
    ReadLine(fd, &line);
  } catch (...) {
    if (have) tcsetattr(fd, TCSAFLUSH, &saved);
    throw;
  }
  if (have) tcsetattr(fd, TCSAFLUSH, &saved);
  std::fprintf(stderr, "\n");
  return line;
}

}  // namespace

std::string ReadNewPassword(int fd, const std::string& name) {
  std::string password;
  if (isatty(fd)) {
    password = Ask(fd, "password for " + name + ": ");
    if (password.empty()) throw InvalidArgument("the password is empty");
    if (Ask(fd, "again: ") != password) throw InvalidArgument("the two passwords differ");
  } else {
    ReadLine(fd, &password);
    if (password.empty()) {
      throw InvalidArgument("the password is empty (give it on standard input, one line)");
    }
  }
  return password;
}

int RunUserCommand(const UserCommand& c) {
  if (c.users_file.empty()) {
    throw InvalidArgument("user: --users FILE names the operator accounts file");
  }
  // Only the first `user add` makes the file.
  OperatorAccounts accounts = c.verb == UserCommand::Verb::kAdd
                                  ? OperatorAccounts::LoadOrEmpty(c.users_file)
                                  : OperatorAccounts::Load(c.users_file);
  switch (c.verb) {
    case UserCommand::Verb::kList:
      for (const std::string& name : accounts.Names()) std::printf("%s\n", name.c_str());
      return kExitOk;
    case UserCommand::Verb::kAdd: {
      // The name first: no password is asked for an account that cannot be made.
      CheckOperatorName(c.name);
      if (accounts.Contains(c.name)) {
        throw InvalidArgument(c.users_file + ": operator '" + c.name + "' already has an account");
      }
      accounts.Add(c.name, ReadNewPassword(STDIN_FILENO, c.name));
      accounts.Save(c.users_file);
      std::printf("added operator '%s' to %s (%zu account(s))\n", c.name.c_str(),
                  c.users_file.c_str(), accounts.size());
      return kExitOk;
    }
    case UserCommand::Verb::kRemove:
      if (!accounts.Contains(c.name)) {
        throw InvalidArgument(c.users_file + ": no operator account '" + c.name + "'");
      }
      accounts.Remove(c.name);
      accounts.Save(c.users_file);
      std::printf("removed operator '%s' from %s (%zu account(s) left)\n", c.name.c_str(),
                  c.users_file.c_str(), accounts.size());
      return kExitOk;
  }
  return kExitOk;
}

}  // namespace fdi::services

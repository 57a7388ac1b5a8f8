#pragma once

#include <string>

namespace fdi::services {

/// `host_console user add|remove|list` on the accounts file of `--users FILE`.
struct UserCommand {
  enum class Verb { kAdd, kRemove, kList };
  Verb verb = Verb::kList;
  std::string name;        ///< add, remove
  std::string users_file;  ///< required
};

/// Runs a `user` command: add reads the password from standard input (ReadNewPassword) and
/// writes the file (mode 0600; created if absent), remove rewrites it without the account,
/// list prints the names, one a line. A console running on the file reads it again within a
/// second (a removed account's sessions end). @throws fdi::InvalidArgument (exit 2): no
/// --users, a bad or duplicate name, an unknown one, an empty password, the file refused.
int RunUserCommand(const UserCommand& command);

/// A new password from file descriptor `fd`: on a terminal, asked twice with the echo off (the
/// two must match); else one line (`printf 'pw\n' | host_console user add alice ...`), its
/// line end removed. @throws fdi::InvalidArgument (empty, or the two differ).
std::string ReadNewPassword(int fd, const std::string& name);

}  // namespace fdi::services

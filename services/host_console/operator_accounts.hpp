#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fdi::services {

/// scrypt's cost parameters (RFC 7914): CPU/memory cost N (a power of 2), block size r,
/// parallelism p. Defaults N = 2^15, r = 8, p = 1: 32 MiB and about 0.1 s per hash.
struct ScryptParams {
  std::uint64_t n = std::uint64_t{1} << 15;
  std::uint64_t r = 8;
  std::uint64_t p = 1;
};

/// Checks an operator's name: 1 to 64 bytes, no ':' (the file's separator), no control
/// characters. @throws fdi::InvalidArgument saying which rule it breaks.
void CheckOperatorName(const std::string& name);

/// `scrypt$N$r$p$salt$hash` (salt: 16 random bytes from RAND_bytes, hash: 32 bytes, both
/// base64): what the accounts file stores of a password. Two calls with the same password
/// differ (the salt). @throws fdi::InvalidArgument (an empty password, or one over 1024 bytes),
/// std::runtime_error (OpenSSL failed).
std::string HashPassword(const std::string& password, const ScryptParams& params = {});

/// Whether `password` is the one `stored` (a HashPassword result) was made from; the hashes
/// are compared in constant time (CRYPTO_memcmp). False for a malformed `stored`.
bool VerifyPassword(const std::string& password, const std::string& stored);

/// The operator accounts of the web console (`--users FILE`): one `name:scrypt$N$r$p$salt$hash`
/// line per account, in the order they were added; blank lines and `#` comments are skipped.
/// The file is the owner's alone: one that group or others may read or write is refused (as
/// ssh refuses such a key), and Save writes mode 0600.
class OperatorAccounts {
 public:
  /// Reads `path`. @throws fdi::InvalidArgument naming the file: it cannot be read, is not a
  /// regular file, is open to group or others (with the chmod that fixes it), or a line is
  /// malformed or repeats a name (with its line number).
  static OperatorAccounts Load(const std::string& path);
  /// Load, or no accounts if `path` does not exist (the first `user add`).
  static OperatorAccounts LoadOrEmpty(const std::string& path);

  /// @throws fdi::InvalidArgument: a bad name (CheckOperatorName), a name already there, an
  /// empty password.
  void Add(const std::string& name, const std::string& password, const ScryptParams& params = {});
  /// @throws fdi::InvalidArgument if there is no account `name`.
  void Remove(const std::string& name);
  bool Contains(const std::string& name) const;
  /// The names, in file order.
  std::vector<std::string> Names() const;
  std::size_t size() const { return accounts_.size(); }

  /// Whether `name` has an account with this password. An unknown name costs the same scrypt
  /// as a known one, so that the time taken does not tell which names exist.
  bool Verify(const std::string& name, const std::string& password) const;

  /// Writes every account to `path`, mode 0600, atomically (a temporary file in the same
  /// folder, renamed over it). @throws fdi::InvalidArgument (the folder cannot be written).
  void Save(const std::string& path) const;

 private:
  struct Account {
    std::string name;
    std::string hash;
  };
  std::vector<Account> accounts_;
};

}  // namespace fdi::services

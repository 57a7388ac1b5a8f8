#include "operator_accounts.hpp"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {

constexpr std::size_t kSaltBytes = 16;
constexpr std::size_t kHashBytes = 32;
constexpr std::size_t kMaxPasswordBytes = 1024;
// The most memory a stored hash may ask scrypt for (its V array, 128·r·N bytes): a file made
// by hand with N = 2^30 would otherwise take the console's memory at every login.
constexpr std::uint64_t kMaxScryptMemory = std::uint64_t{256} << 20;
constexpr char kScheme[] = "scrypt";

std::string Base64(const unsigned char* data, std::size_t n) {
  std::string out(4 * ((n + 2) / 3), '\0');
  const int len =
      EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()), data, static_cast<int>(n));
  out.resize(static_cast<std::size_t>(len));
  return out;
}

// Strict base64 with padding (what Base64 writes); false for anything else.
bool FromBase64(const std::string& text, std::vector<unsigned char>* out) {
  if (text.empty() || text.size() % 4 != 0) return false;
  std::size_t pad = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '=') {
      if (i + 2 < text.size()) return false;  // '=' only in the last two places
      ++pad;
    } else if (pad > 0 || !(std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/')) {
      return false;
    }
  }
  out->assign(text.size() / 4 * 3, 0);
  const int len = EVP_DecodeBlock(out->data(), reinterpret_cast<const unsigned char*>(text.data()),
                                  static_cast<int>(text.size()));
  if (len < 0 || static_cast<std::size_t>(len) < pad) return false;
  out->resize(static_cast<std::size_t>(len) - pad);
  return true;
}

std::uint64_t ScryptMemory(const ScryptParams& s) { return 128 * s.r * (s.n + 2 + s.p); }

bool ValidParams(const ScryptParams& s) {
  const bool power_of_two = s.n >= 2 && (s.n & (s.n - 1)) == 0;
  return power_of_two && s.n <= (std::uint64_t{1} << 24) && s.r >= 1 && s.r <= 64 && s.p >= 1 &&
         s.p <= 16 && 128 * s.r * s.n <= kMaxScryptMemory;
}

std::vector<unsigned char> Scrypt(const std::string& password, const unsigned char* salt,
                                  std::size_t salt_len, const ScryptParams& s,
                                  std::size_t out_len) {
  std::vector<unsigned char> key(out_len);
  // maxmem: scrypt's own need and a margin (OpenSSL's default, 32 MiB, is just below
  // N = 2^15, r = 8).
  if (EVP_PBE_scrypt(password.data(), password.size(), salt, salt_len, s.n, s.r, s.p,
                     ScryptMemory(s) + (1 << 20), key.data(), key.size()) != 1) {
    throw std::runtime_error("scrypt failed (OpenSSL EVP_PBE_scrypt)");
  }
  return key;
}

struct ParsedHash {
  ScryptParams params;
  std::vector<unsigned char> salt, hash;
};

bool ParseUint(const std::string& text, std::uint64_t* out) {
  if (text.empty() || text.size() > 10) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  *out = v;
  return true;
}

// `scrypt$N$r$p$salt$hash`; false if malformed or its parameters are out of bounds.
bool ParseHash(const std::string& stored, ParsedHash* out) {
  std::vector<std::string> f;
  std::stringstream in(stored);
  for (std::string part; std::getline(in, part, '$');) f.push_back(part);
  if (f.size() != 6 || f[0] != kScheme) return false;
  if (!ParseUint(f[1], &out->params.n) || !ParseUint(f[2], &out->params.r) ||
      !ParseUint(f[3], &out->params.p) || !ValidParams(out->params)) {
    return false;
  }
  if (!FromBase64(f[4], &out->salt) || out->salt.size() < 8) return false;
  if (!FromBase64(f[5], &out->hash) || out->hash.size() < 16 || out->hash.size() > 64) return false;
  return true;
}

void CheckPassword(const std::string& password) {
  if (password.empty()) throw InvalidArgument("the password is empty");
  if (password.size() > kMaxPasswordBytes) {
    throw InvalidArgument("the password is longer than " + std::to_string(kMaxPasswordBytes) +
                          " bytes");
  }
}

std::string ModeText(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

}  // namespace

void CheckOperatorName(const std::string& name) {
  if (name.empty() || name.size() > 64) {
    throw InvalidArgument("operator name '" + name + "': 1 to 64 characters (has " +
                          std::to_string(name.size()) + ")");
  }
  for (unsigned char c : name) {
    if (c == ':') throw InvalidArgument("operator name '" + name + "': no ':' allowed");
    if (c < 0x20 || c == 0x7f) {
      throw InvalidArgument("operator name: no control characters allowed");
    }
  }
}

std::string HashPassword(const std::string& password, const ScryptParams& params) {
  CheckPassword(password);
  if (!ValidParams(params)) throw InvalidArgument("scrypt parameters out of bounds");
  unsigned char salt[kSaltBytes];
  if (RAND_bytes(salt, sizeof salt) != 1) throw std::runtime_error("RAND_bytes failed");
  const std::vector<unsigned char> hash = Scrypt(password, salt, sizeof salt, params, kHashBytes);
  return std::string(kScheme) + "$" + std::to_string(params.n) + "$" + std::to_string(params.r) +
         "$" + std::to_string(params.p) + "$" + Base64(salt, sizeof salt) + "$" +
         Base64(hash.data(), hash.size());
}

bool VerifyPassword(const std::string& password, const std::string& stored) {
  ParsedHash h;
  if (!ParseHash(stored, &h) || password.size() > kMaxPasswordBytes) return false;
  const std::vector<unsigned char> key =
      Scrypt(password, h.salt.data(), h.salt.size(), h.params, h.hash.size());
  return CRYPTO_memcmp(key.data(), h.hash.data(), key.size()) == 0;
}

OperatorAccounts OperatorAccounts::Load(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    throw InvalidArgument(path + ": cannot read the operator accounts (" + std::strerror(errno) +
                          ")");
  }
  if (!S_ISREG(st.st_mode)) throw InvalidArgument(path + ": the operator accounts are not a file");
  if ((st.st_mode & 077) != 0) {
    throw InvalidArgument(path + ": the operator accounts are open to group or others (mode " +
                          ModeText(st.st_mode) + "); refused — chmod 600 " + path);
  }
  std::ifstream in(path);
  if (!in) {
    throw InvalidArgument(path + ": cannot read the operator accounts (" + std::strerror(errno) +
                          ")");
  }
  OperatorAccounts accounts;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      throw InvalidArgument(where + "expected name:scrypt$N$r$p$salt$hash");
    }
    Account a{line.substr(0, colon), line.substr(colon + 1)};
    try {
      CheckOperatorName(a.name);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(where + e.what());
    }
    ParsedHash parsed;
    if (!ParseHash(a.hash, &parsed)) {
      throw InvalidArgument(where + "the password hash of '" + a.name +
                            "' is not scrypt$N$r$p$salt$hash (base64, N a power of 2, at most " +
                            std::to_string(kMaxScryptMemory >> 20) + " MiB)");
    }
    if (accounts.Contains(a.name)) throw InvalidArgument(where + "'" + a.name + "' again");
    accounts.accounts_.push_back(std::move(a));
  }
  return accounts;
}

OperatorAccounts OperatorAccounts::LoadOrEmpty(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 && errno == ENOENT) return {};
  return Load(path);
}

void OperatorAccounts::Add(const std::string& name, const std::string& password,
                           const ScryptParams& params) {
  CheckOperatorName(name);
  if (Contains(name)) throw InvalidArgument("operator '" + name + "' already has an account");
  accounts_.push_back({name, HashPassword(password, params)});
}

void OperatorAccounts::Remove(const std::string& name) {
  const auto it = std::find_if(accounts_.begin(), accounts_.end(),
                               [&](const Account& a) { return a.name == name; });
  if (it == accounts_.end()) throw InvalidArgument("no operator account '" + name + "'");
  accounts_.erase(it);
}

bool OperatorAccounts::Contains(const std::string& name) const {
  return std::any_of(accounts_.begin(), accounts_.end(),
                     [&](const Account& a) { return a.name == name; });
}

std::vector<std::string> OperatorAccounts::Names() const {
  std::vector<std::string> names;
  for (const Account& a : accounts_) names.push_back(a.name);
  return names;
}

bool OperatorAccounts::Verify(const std::string& name, const std::string& password) const {
  // An unknown name is checked against a hash of the default cost, made once.
  static const std::string kDecoy = HashPassword("decoy password, never an account's");
  for (const Account& a : accounts_) {
    if (a.name == name) return VerifyPassword(password, a.hash);
  }
  VerifyPassword(password, kDecoy);
  return false;
}

void OperatorAccounts::Save(const std::string& path) const {
  std::string text;
  for (const Account& a : accounts_) text += a.name + ":" + a.hash + "\n";
  const std::string temp = path + ".tmp." + std::to_string(getpid());
  const int fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw InvalidArgument(path + ": cannot write the operator accounts (" + std::strerror(errno) +
                          ")");
  }
  // The mode again: open's is reduced by the umask, and a leftover file keeps its own.
  bool ok = fchmod(fd, 0600) == 0;
  for (std::size_t done = 0; ok && done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && fsync(fd) == 0;
  const int saved = errno;
  ok = close(fd) == 0 && ok;
  if (!ok || rename(temp.c_str(), path.c_str()) != 0) {
    const int why = ok ? errno : saved;
    unlink(temp.c_str());
    throw InvalidArgument(path + ": cannot write the operator accounts (" + std::strerror(why) +
                          ")");
  }
}

}  // namespace fdi::services

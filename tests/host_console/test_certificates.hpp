// Throwaway self-signed certificates for the TLS tests (OpenSSL 3, in process: no openssl CLI).
#pragma once

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace fdi::services::testing {

/// Writes a P-256 key (PEM, encrypted with `passphrase` if one is given) to `key_file` and a
/// self-signed certificate of it for CN=localhost, valid from now + `from_s` to now + `to_s`,
/// to `cert_file`.
inline void WriteSelfSigned(const std::string& cert_file, const std::string& key_file,
                            long from_s = -60, long to_s = 86400,
                            const std::string& passphrase = "") {
  EVP_PKEY* key = EVP_EC_gen("P-256");
  X509* x = X509_new();
  if (key == nullptr || x == nullptr) throw std::runtime_error("OpenSSL: no key or certificate");
  X509_set_version(x, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x), 1);
  X509_gmtime_adj(X509_getm_notBefore(x), from_s);
  X509_gmtime_adj(X509_getm_notAfter(x), to_s);
  X509_set_pubkey(x, key);
  X509_NAME* name = X509_get_subject_name(x);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("localhost"), -1, -1, 0);
  X509_set_issuer_name(x, name);
  X509_sign(x, key, EVP_sha256());
  std::FILE* c = std::fopen(cert_file.c_str(), "w");
  std::FILE* k = std::fopen(key_file.c_str(), "w");
  if (c == nullptr || k == nullptr) throw std::runtime_error("cannot write " + cert_file);
  PEM_write_X509(c, x);
  if (passphrase.empty()) {
    PEM_write_PrivateKey(k, key, nullptr, nullptr, 0, nullptr, nullptr);
  } else {
    PEM_write_PKCS8PrivateKey(k, key, EVP_aes_256_cbc(), nullptr, 0, nullptr,
                              const_cast<char*>(passphrase.c_str()));
  }
  std::fclose(c);
  std::fclose(k);
  X509_free(x);
  EVP_PKEY_free(key);
}

}  // namespace fdi::services::testing

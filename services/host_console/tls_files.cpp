#include "tls_files.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct PkeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
using Bio = std::unique_ptr<BIO, BioFree>;

std::string ReadFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InvalidArgument(path + " (" + what + "): cannot read it (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// OpenSSL's latest error, for a message; the queue is emptied (httplib reads it later).
std::string OpenSslError() {
  const unsigned long code = ERR_peek_last_error();
  char text[256] = "";
  if (code != 0) ERR_error_string_n(code, text, sizeof text);
  ERR_clear_error();
  return text;
}

std::string Printed(const std::function<void(BIO*)>& print) {
  Bio bio(BIO_new(BIO_s_mem()));
  print(bio.get());
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : "";
}

std::string TimeText(const ASN1_TIME* t) {
  return Printed([t](BIO* b) { ASN1_TIME_print(b, t); });
}

// No one is there to type a passphrase: an encrypted key fails instead of prompting.
int NoPassphrase(char*, int, int, void*) { return 0; }

}  // namespace

TlsCertificateInfo CheckTlsFiles(const std::string& cert_file, const std::string& key_file) {
  const std::string cert_text = ReadFile(cert_file, "--tls-cert");
  Bio cert_bio(BIO_new_mem_buf(cert_text.data(), static_cast<int>(cert_text.size())));
  std::unique_ptr<X509, X509Free> cert(
      PEM_read_bio_X509(cert_bio.get(), nullptr, NoPassphrase, nullptr));
  if (!cert) {
    const std::string why = OpenSslError();
    throw InvalidArgument(cert_file + " (--tls-cert): not a PEM certificate (expected a " +
                          "-----BEGIN CERTIFICATE----- block; " + why + ")");
  }
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.get());
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.get());
  if (X509_cmp_current_time(not_after) < 0) {
    throw InvalidArgument(cert_file + " (--tls-cert): the certificate expired on " +
                          TimeText(not_after));
  }
  if (X509_cmp_current_time(not_before) > 0) {
    throw InvalidArgument(cert_file + " (--tls-cert): the certificate is not valid before " +
                          TimeText(not_before));
  }

  const std::string key_text = ReadFile(key_file, "--tls-key");
  Bio key_bio(BIO_new_mem_buf(key_text.data(), static_cast<int>(key_text.size())));
  std::unique_ptr<EVP_PKEY, PkeyFree> key(
      PEM_read_bio_PrivateKey(key_bio.get(), nullptr, NoPassphrase, nullptr));
  if (!key) {
    const std::string why = OpenSslError();
    if (key_text.find("ENCRYPTED") != std::string::npos) {
      throw InvalidArgument(key_file +
                            " (--tls-key): the private key is encrypted; a key with a passphrase "
                            "is not supported (openssl pkey -in KEY -out PLAIN.pem)");
    }
    throw InvalidArgument(key_file + " (--tls-key): not a PEM private key (expected a " +
                          "-----BEGIN PRIVATE KEY----- block; " + why + ")");
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    OpenSslError();
    throw InvalidArgument(key_file + " (--tls-key): the key does not match the certificate " +
                          cert_file);
  }
  TlsCertificateInfo info;
  info.subject = Printed([&](BIO* b) {
    X509_NAME_print_ex(b, X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  });
  info.not_after = TimeText(not_after);
  return info;
}

}  // namespace fdi::services

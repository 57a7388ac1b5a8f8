#include "fdi/services/security.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void Fail(const std::string& file, const std::string& reason) {
  throw InvalidArgument("security: " + file + ": " + reason);
}

// OpenSSL's queued errors as one line (and the queue emptied).
std::string OpensslErrors() {
  std::string out;
  while (unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? "no detail from OpenSSL" : out;
}

// The whole file; a missing, unreadable or empty one fails with its reason.
std::string ReadWhole(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) Fail(file, std::string("cannot read it (") + std::strerror(errno) + ")");
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().empty()) Fail(file, "is empty");
  return s.str();
}

Bio MemoryBio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

X509Ptr ReadCertificate(const std::string& file) {
  const std::string pem = ReadWhole(file);
  Bio bio = MemoryBio(pem);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) Fail(file, "is not a PEM certificate (" + OpensslErrors() + ")");
  return cert;
}

std::string Rfc2253(const X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string Asn1Time(const ASN1_TIME* t) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// A certificate's validity period against `now`.
void CheckValidity(const std::string& file, const X509* cert, std::time_t now,
                   const std::string& what) {
  std::time_t t = now;
  if (X509_cmp_time(X509_get0_notBefore(cert), &t) > 0) {
    Fail(file, what + " is not valid before " + Asn1Time(X509_get0_notBefore(cert)));
  }
  if (X509_cmp_time(X509_get0_notAfter(cert), &t) < 0) {
    Fail(file, what + " expired on " + Asn1Time(X509_get0_notAfter(cert)));
  }
}

StorePtr StoreOf(X509* ca, std::time_t now) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM* param = X509_STORE_get0_param(store.get());
  X509_VERIFY_PARAM_set_time(param, now);
  return store;
}

// Fast DDS compares subjects as RFC 2253 strings, spaces around the separators ignored.
std::string NormalisedDn(const std::string& dn) {
  std::string out;
  std::string part;
  const auto flush = [&] {
    const auto b = part.find_first_not_of(" \t\r\n");
    const auto e = part.find_last_not_of(" \t\r\n");
    if (b != std::string::npos) {
      std::string p = part.substr(b, e - b + 1);
      const auto eq = p.find('=');
      if (eq != std::string::npos) {
        std::string k = p.substr(0, eq), v = p.substr(eq + 1);
        k.erase(k.find_last_not_of(' ') + 1);
        v.erase(0, v.find_first_not_of(' '));
        p = k + "=" + v;
      }
      out += (out.empty() ? "" : ",") + p;
    }
    part.clear();
  };
  for (char c : dn) {
    if (c == ',') {
      flush();
    } else {
      part += c;
    }
  }
  flush();
  return out;
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) of a permissions <validity>; false if malformed.
bool ParseStamp(const char* text, std::time_t* out) {
  if (text == nullptr) return false;
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return false;
  *out = timegm(&tm);
  return true;
}

// The document a CA signed (S/MIME, `openssl smime -sign -text`), verified the way Fast DDS
// 2.9.1 does (PKCS7_verify with PKCS7_TEXT against the CA), as its text.
std::string VerifiedDocument(const std::string& file, X509_STORE* store, const std::string& ca) {
  const std::string smime = ReadWhole(file);
  Bio in = MemoryBio(smime);
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    ERR_clear_error();
    Fail(file,
         "is not an S/MIME signed document (sign it: openssl smime -sign -text -in DOC.xml "
         "-signer ca.pem -inkey ca.key -out DOC.p7s)");
  }
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1) {
    const std::string why = OpensslErrors();
    // Signed by the CA, but the content lacks the text/plain header -text adds.
    if (content != nullptr) {
      Bio again = MemoryBio(smime);
      BIO* content2 = nullptr;
      Pkcs7Ptr p7b(SMIME_read_PKCS7(again.get(), &content2));
      Bio content2_owner(content2);
      Bio sink(BIO_new(BIO_s_mem()));
      if (p7b && PKCS7_verify(p7b.get(), nullptr, store, content2, sink.get(), 0) == 1) {
        Fail(file, "was signed without -text (Fast DDS 2.9.1 needs openssl smime -sign -text)");
      }
      ERR_clear_error();
    }
    Fail(file, "its signature does not verify against the CA " + ca +
                   " (signed by another CA, altered, or a CA without digitalSignature in its "
                   "keyUsage): " +
                   why);
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void CheckGovernance(const std::string& file, const std::string& xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    Fail(file, std::string("the signed document is not XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || root->FirstChildElement("domain_access_rules") == nullptr) {
    Fail(file, "is not a governance document (no <dds><domain_access_rules>)");
  }
}

// The grant of `subject` in the permissions document, checked for validity at `now`.
void CheckPermissions(const std::string& file, const std::string& xml, const std::string& subject,
                      std::time_t now) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    Fail(file, std::string("the signed document is not XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  const tinyxml2::XMLElement* permissions =
      root != nullptr ? root->FirstChildElement("permissions") : nullptr;
  if (permissions == nullptr) Fail(file, "is not a permissions document (no <dds><permissions>)");
  const std::string wanted = NormalisedDn(subject);
  for (const tinyxml2::XMLElement* g = permissions->FirstChildElement("grant"); g != nullptr;
       g = g->NextSiblingElement("grant")) {
    const tinyxml2::XMLElement* s = g->FirstChildElement("subject_name");
    if (s == nullptr || s->GetText() == nullptr || NormalisedDn(s->GetText()) != wanted) continue;
    const char* name = g->Attribute("name");
    const std::string grant = std::string("grant '") + (name != nullptr ? name : "") + "'";
    const tinyxml2::XMLElement* validity = g->FirstChildElement("validity");
    std::time_t from = 0, to = 0;
    if (validity == nullptr ||
        !ParseStamp(validity->FirstChildElement("not_before") != nullptr
                        ? validity->FirstChildElement("not_before")->GetText()
                        : nullptr,
                    &from) ||
        !ParseStamp(validity->FirstChildElement("not_after") != nullptr
                        ? validity->FirstChildElement("not_after")->GetText()
                        : nullptr,
                    &to)) {
      Fail(file, grant + " has no valid <validity><not_before>/<not_after> (YYYY-MM-DDTHH:MM:SS)");
    }
    if (now < from) {
      Fail(file, grant + " is not valid before " +
                     validity->FirstChildElement("not_before")->GetText() + " UTC");
    }
    if (now > to) {
      Fail(file,
           grant + " expired on " + validity->FirstChildElement("not_after")->GetText() + " UTC");
    }
    return;
  }
  Fail(file, "grants nothing to " + subject + " (no <grant> with that <subject_name>)");
}

}  // namespace

SecurityFiles SecurityFilesOf(const std::string& dir, const std::string& identity) {
  if (dir.empty()) throw InvalidArgument("--secure needs the PKI folder (deploy/security)");
  if (identity.empty() || identity.find('/') != std::string::npos) {
    throw InvalidArgument("security: the identity name '" + identity + "' is not a folder name");
  }
  namespace fs = std::filesystem;
  const fs::path root = fs::absolute(dir).lexically_normal();
  if (!fs::is_directory(root)) {
    throw InvalidArgument("security: " + root.string() +
                          " is not a folder (make it: deploy/security/make_pki.sh --out " + dir +
                          ")");
  }
  SecurityFiles f;
  f.identity = identity;
  f.ca = (root / "ca.pem").string();
  f.permissions_ca =
      fs::exists(root / "permissions_ca.pem") ? (root / "permissions_ca.pem").string() : f.ca;
  f.certificate = (root / "identities" / identity / "cert.pem").string();
  f.private_key = (root / "identities" / identity / "key.pem").string();
  f.governance = (root / "governance.p7s").string();
  f.permissions = (root / "permissions.p7s").string();
  return f;
}

std::string CheckSecurityFiles(const SecurityFiles& f, std::time_t now) {
  ERR_clear_error();
  X509Ptr ca = ReadCertificate(f.ca);
  if (X509_check_ca(ca.get()) == 0) Fail(f.ca, "is not a CA certificate (basicConstraints CA)");
  CheckValidity(f.ca, ca.get(), now, "the CA certificate");

  X509Ptr cert = ReadCertificate(f.certificate);
  CheckValidity(f.certificate, cert.get(), now, "the certificate of " + f.identity);
  StorePtr store = StoreOf(ca.get(), now);
  {
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      Fail(f.certificate, "is not issued by the identity CA " + f.ca + " (" +
                              X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) +
                              ")");
    }
  }
  const std::string subject = Rfc2253(X509_get_subject_name(cert.get()));

  const std::string key_pem = ReadWhole(f.private_key);
  Bio key_bio = MemoryBio(key_pem);
  KeyPtr key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  if (!key) Fail(f.private_key, "is not a PEM private key (" + OpensslErrors() + ")");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    Fail(f.private_key, "is not the key of " + f.certificate);
  }
  struct stat st {};
  if (stat(f.private_key.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    spdlog::warn("security: {} can be read by other users (chmod 600 it)", f.private_key);
  }

  X509Ptr permissions_ca = ReadCertificate(f.permissions_ca);
  if (X509_check_ca(permissions_ca.get()) == 0) {
    Fail(f.permissions_ca, "is not a CA certificate (basicConstraints CA)");
  }
  CheckValidity(f.permissions_ca, permissions_ca.get(), now, "the permissions CA certificate");
  StorePtr documents = StoreOf(permissions_ca.get(), now);
  CheckGovernance(f.governance, VerifiedDocument(f.governance, documents.get(), f.permissions_ca));
  CheckPermissions(f.permissions,
                   VerifiedDocument(f.permissions, documents.get(), f.permissions_ca), subject,
                   now);
  return subject;
}

void AddSecurityProperties(const SecurityFiles& f,
                           eprosima::fastrtps::rtps::PropertyPolicy* properties) {
  auto& p = properties->properties();
  const auto add = [&p](const std::string& name, const std::string& value) {
    p.emplace_back(name, value);
  };
  const auto uri = [](const std::string& file) { return "file://" + file; };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  add("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace fdi::services

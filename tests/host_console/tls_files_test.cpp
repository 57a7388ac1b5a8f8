// The web console's TLS files checked before it starts (services/host_console/tls_files.hpp):
// each refusal names the file and says why.
#include "tls_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "fdi/common/error.hpp"
#include "test_certificates.hpp"

namespace fdi::services {
namespace {

class TlsFilesTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) {
    return ::testing::TempDir() + "/tls_" + std::to_string(getpid()) + "_" + name;
  }
  // The message CheckTlsFiles refuses cert/key with.
  static std::string Refusal(const std::string& cert, const std::string& key) {
    try {
      CheckTlsFiles(cert, key);
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted " << cert << " and " << key;
    return "";
  }
};

TEST_F(TlsFilesTest, AMatchingValidPairIsAccepted) {
  const std::string cert = Path("cert.pem"), key = Path("key.pem");
  testing::WriteSelfSigned(cert, key);
  const TlsCertificateInfo info = CheckTlsFiles(cert, key);
  EXPECT_EQ(info.subject, "CN=localhost");
  EXPECT_NE(info.not_after.find("GMT"), std::string::npos) << info.not_after;
}

TEST_F(TlsFilesTest, MissingOrGarbageFilesAreNamed) {
  const std::string cert = Path("c.pem"), key = Path("k.pem");
  testing::WriteSelfSigned(cert, key);
  std::string why = Refusal(Path("absent.pem"), key);
  EXPECT_NE(why.find(Path("absent.pem") + " (--tls-cert): cannot read it (No such file"),
            std::string::npos)
      << why;
  why = Refusal(cert, Path("absent-key.pem"));
  EXPECT_NE(why.find(Path("absent-key.pem") + " (--tls-key): cannot read it"), std::string::npos)
      << why;
  const std::string garbage = Path("garbage.pem");
  std::ofstream(garbage) << "hello\n";
  why = Refusal(garbage, key);
  EXPECT_NE(why.find(garbage + " (--tls-cert): not a PEM certificate"), std::string::npos) << why;
  why = Refusal(cert, garbage);
  EXPECT_NE(why.find(garbage + " (--tls-key): not a PEM private key"), std::string::npos) << why;
  // The two swapped.
  why = Refusal(key, cert);
  EXPECT_NE(why.find(key + " (--tls-cert): not a PEM certificate"), std::string::npos) << why;
}

TEST_F(TlsFilesTest, AKeyOfAnotherCertificateIsRefused) {
  const std::string cert = Path("a.pem"), key = Path("a.key"), other = Path("b.key");
  testing::WriteSelfSigned(cert, key);
  testing::WriteSelfSigned(Path("b.pem"), other);
  const std::string why = Refusal(cert, other);
  EXPECT_NE(why.find(other + " (--tls-key): the key does not match the certificate " + cert),
            std::string::npos)
      << why;
}

TEST_F(TlsFilesTest, ExpiredAndNotYetValidCertificatesAreRefused) {
  const std::string cert = Path("old.pem"), key = Path("old.key");
  testing::WriteSelfSigned(cert, key, -2 * 86400, -86400);
  std::string why = Refusal(cert, key);
  EXPECT_NE(why.find(cert + " (--tls-cert): the certificate expired on "), std::string::npos)
      << why;
  testing::WriteSelfSigned(cert, key, 86400, 2 * 86400);
  why = Refusal(cert, key);
  EXPECT_NE(why.find("the certificate is not valid before "), std::string::npos) << why;
}

TEST_F(TlsFilesTest, AnEncryptedKeyIsRefusedWithoutAPrompt) {
  const std::string cert = Path("e.pem"), key = Path("e.key");
  testing::WriteSelfSigned(cert, key, -60, 86400, "passphrase");
  const std::string why = Refusal(cert, key);
  EXPECT_NE(why.find(key + " (--tls-key): the private key is encrypted"), std::string::npos) << why;
}

}  // namespace
}  // namespace fdi::services

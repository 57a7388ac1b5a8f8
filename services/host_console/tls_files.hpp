#pragma once

#include <string>

namespace fdi::services {

/// What CheckTlsFiles found in a usable certificate.
struct TlsCertificateInfo {
  std::string subject;    ///< e.g. "CN=console.example"
  std::string not_after;  ///< e.g. "Jan 31 12:00:00 2027 GMT"
};

/// Checks the web console's TLS files before the server starts (`--tls-cert`, `--tls-key`,
/// PEM): the certificate (the first of `cert_file`, which may be followed by its chain) parses,
/// is valid now (not expired, not before its start), the key parses (an encrypted key is not
/// supported: there is no one to type its passphrase) and is the certificate's.
/// @throws fdi::InvalidArgument naming the file and the reason.
TlsCertificateInfo CheckTlsFiles(const std::string& cert_file, const std::string& key_file);

}  // namespace fdi::services

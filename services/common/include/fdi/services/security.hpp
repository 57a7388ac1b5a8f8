#pragma once

#include <ctime>
#include <string>

namespace eprosima::fastrtps::rtps {
class PropertyPolicy;
}

namespace fdi::services {

/// The DDS Security files of one identity, in a PKI folder made by
/// deploy/security/make_pki.sh (docs/SECURITY.md): the CA (identity and permissions CA), the
/// identity's certificate and key, and the signed governance and permissions documents.
struct SecurityFiles {
  std::string identity;        ///< NAME of identities/NAME
  std::string ca;              ///< identity CA
  std::string permissions_ca;  ///< signs the documents (the same file unless the PKI has two)
  std::string certificate, private_key, governance, permissions;
};

/// The files of `identity` in `dir`: DIR/ca.pem (identity CA, and permissions CA unless
/// DIR/permissions_ca.pem exists), DIR/identities/NAME/{cert,key}.pem, DIR/governance.p7s,
/// DIR/permissions.p7s (absolute paths).
/// @throws fdi::InvalidArgument for an empty folder or identity name.
SecurityFiles SecurityFilesOf(const std::string& dir, const std::string& identity);

/// Checks what Fast DDS 2.9.1 checks when it creates a secure participant, and says why a file
/// fails, which Fast DDS mostly does not ("initialization error"; docs/NETWORK.md, "DDS Security"):
/// every file present, readable and not empty; the CAs CA certificates valid at `now`; the
/// identity's certificate valid at `now` and issued by the identity CA; the key its certificate's;
/// both documents S/MIME signed by the permissions CA with `-text`; the permissions holding a grant
/// for the certificate's subject (RFC 2253), valid at `now`. A key readable by others is warned of.
/// @returns the certificate's subject (RFC 2253).
/// @throws fdi::InvalidArgument "security: FILE: reason".
std::string CheckSecurityFiles(const SecurityFiles& files, std::time_t now = std::time(nullptr));

/// Fast DDS's built-in plugins on these files (PKI-DH authentication, Access-Permissions,
/// AES-GCM-GMAC): the participant properties `dds.sec.*`, with file:// URIs.
void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastrtps::rtps::PropertyPolicy* properties);

}  // namespace fdi::services

#include "common/dds/security.h"

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dnmpc {
namespace {

// The file's text; throws naming the file and the expected content when it is missing,
// unreadable or lacks `marker`.
std::string checkedFile(const std::string& path, const std::string& role,
                        const std::string& marker) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::invalid_argument("keystore: " + path + " (" + role +
                                ") does not exist; make the keystore with "
                                "dnmpc-keys init DIR --scenario FILE");
  }
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw std::invalid_argument("keystore: " + path + " (" + role + ") cannot be read");
  }
  if (text.str().find(marker) == std::string::npos) {
    throw std::invalid_argument("keystore: " + path + " (" + role + ") is not a " + marker +
                                " as dnmpc-keys writes it");
  }
  return text.str();
}

std::string fileUri(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

std::string agentIdentity(int agent_id) { return "agent_" + std::to_string(agent_id); }

std::string driverIdentity(int vehicle_id) { return "driver_" + std::to_string(vehicle_id); }

SecurityFiles keystoreFiles(const std::string& directory, const std::string& identity) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw std::invalid_argument("keystore: " + directory +
                                " is not a directory; make one with dnmpc-keys init " + directory +
                                " --scenario FILE");
  }
  const std::string own = directory + "/" + identity;
  if (!std::filesystem::is_directory(own, error)) {
    throw std::invalid_argument("keystore: " + directory + " has no identity '" + identity +
                                "' (no directory " + own +
                                "); was it made for another scenario?");
  }
  SecurityFiles files;
  files.identity_ca = directory + "/identity_ca.pem";
  files.permissions_ca = directory + "/permissions_ca.pem";
  files.governance = directory + "/governance.p7s";
  files.identity_certificate = own + "/cert.pem";
  files.private_key = own + "/key.pem";
  files.permissions = own + "/permissions.p7s";
  const std::string certificate = "-----BEGIN CERTIFICATE-----";
  checkedFile(files.identity_ca, "identity CA certificate", certificate);
  checkedFile(files.permissions_ca, "permissions CA certificate", certificate);
  checkedFile(files.identity_certificate, "identity certificate", certificate);
  checkedFile(files.private_key, "private key", "PRIVATE KEY-----");
  checkedFile(files.governance, "signed governance", "pkcs7-signature");
  checkedFile(files.permissions, "signed permissions", "pkcs7-signature");
  return files;
}

void applySecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  auto& properties = qos->properties().properties();
  auto add = [&](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", fileUri(files.identity_ca));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", fileUri(files.identity_certificate));
  add("dds.sec.auth.builtin.PKI-DH.private_key", fileUri(files.private_key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", fileUri(files.permissions_ca));
  add("dds.sec.access.builtin.Access-Permissions.governance", fileUri(files.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", fileUri(files.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace dnmpc

#include "agent/openssl_plan_signature.h"

#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <map>
#include <stdexcept>

#include "common/dds/security.h"

namespace dnmpc {
namespace {

struct KeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
struct CertificateFree {
  void operator()(X509* certificate) const { X509_free(certificate); }
};
struct ContextFree {
  void operator()(EVP_MD_CTX* context) const { EVP_MD_CTX_free(context); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Certificate = std::unique_ptr<X509, CertificateFree>;
using Context = std::unique_ptr<EVP_MD_CTX, ContextFree>;

std::string opensslError() {
  char text[256] = "no OpenSSL error";
  if (const unsigned long code = ERR_get_error(); code != 0) ERR_error_string_n(code, text, sizeof text);
  ERR_clear_error();
  return text;
}

Certificate readCertificate(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "r");
  if (file == nullptr) throw std::invalid_argument("plan signatures: cannot open " + path);
  Certificate certificate(PEM_read_X509(file, nullptr, nullptr, nullptr));
  std::fclose(file);
  if (!certificate) {
    throw std::invalid_argument("plan signatures: " + path + " is not a PEM certificate (" +
                                opensslError() + ")");
  }
  return certificate;
}

class OpensslSigner : public PlanSigner {
 public:
  explicit OpensslSigner(Key key) : key_(std::move(key)) {}
  std::vector<std::uint8_t> sign(const TrajectoryPacket& packet) override {
    const std::vector<std::uint8_t> bytes = signedBytes(packet);
    Context context(EVP_MD_CTX_new());
    std::size_t size = 0;
    if (!context || EVP_DigestSignInit(context.get(), nullptr, EVP_sha256(), nullptr, key_.get()) != 1 ||
        EVP_DigestSign(context.get(), nullptr, &size, bytes.data(), bytes.size()) != 1) {
      throw std::runtime_error("plan signatures: signing failed (" + opensslError() + ")");
    }
    std::vector<std::uint8_t> signature(size);
    // A fresh context: EVP_DigestSign is one-shot.
    context.reset(EVP_MD_CTX_new());
    if (!context || EVP_DigestSignInit(context.get(), nullptr, EVP_sha256(), nullptr, key_.get()) != 1 ||
        EVP_DigestSign(context.get(), signature.data(), &size, bytes.data(), bytes.size()) != 1) {
      throw std::runtime_error("plan signatures: signing failed (" + opensslError() + ")");
    }
    signature.resize(size);
    return signature;
  }

 private:
  Key key_;
};

class OpensslVerifier : public PlanVerifier {
 public:
  explicit OpensslVerifier(std::map<int, Key> keys) : keys_(std::move(keys)) {}
  bool verify(const TrajectoryPacket& packet) const override {
    const auto found = keys_.find(packet.origin_id);
    if (found == keys_.end() || packet.signature.empty()) return false;
    const std::vector<std::uint8_t> bytes = signedBytes(packet);
    Context context(EVP_MD_CTX_new());
    const bool valid =
        context &&
        EVP_DigestVerifyInit(context.get(), nullptr, EVP_sha256(), nullptr, found->second.get()) ==
            1 &&
        EVP_DigestVerify(context.get(), packet.signature.data(), packet.signature.size(),
                         bytes.data(), bytes.size()) == 1;
    ERR_clear_error();  // a bad signature leaves an error on the queue
    return valid;
  }

 private:
  std::map<int, Key> keys_;
};

}  // namespace

std::unique_ptr<PlanSigner> makeKeystoreSigner(const std::string& keystore, int agent_id) {
  const SecurityFiles files = keystoreFiles(keystore, agentIdentity(agent_id));
  std::FILE* file = std::fopen(files.private_key.c_str(), "r");
  if (file == nullptr) {
    throw std::invalid_argument("plan signatures: cannot open " + files.private_key);
  }
  Key key(PEM_read_PrivateKey(file, nullptr, nullptr, nullptr));
  std::fclose(file);
  if (!key) {
    throw std::invalid_argument("plan signatures: " + files.private_key +
                                " is not a PEM private key (" + opensslError() + ")");
  }
  return std::make_unique<OpensslSigner>(std::move(key));
}

std::unique_ptr<PlanVerifier> makeKeystoreVerifier(const std::string& keystore,
                                                   const std::vector<int>& agent_ids) {
  const std::string ca_path = keystore + "/identity_ca.pem";
  Certificate ca = readCertificate(ca_path);
  std::unique_ptr<X509_STORE, decltype(&X509_STORE_free)> store(X509_STORE_new(), X509_STORE_free);
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    throw std::runtime_error("plan signatures: cannot use " + ca_path + " (" + opensslError() + ")");
  }
  std::map<int, Key> keys;
  for (int id : agent_ids) {
    const std::string path = keystore + "/" + agentIdentity(id) + "/cert.pem";
    Certificate certificate = readCertificate(path);
    std::unique_ptr<X509_STORE_CTX, decltype(&X509_STORE_CTX_free)> check(X509_STORE_CTX_new(),
                                                                          X509_STORE_CTX_free);
    if (!check || X509_STORE_CTX_init(check.get(), store.get(), certificate.get(), nullptr) != 1 ||
        X509_verify_cert(check.get()) != 1) {
      const int error = check ? X509_STORE_CTX_get_error(check.get()) : 0;
      throw std::invalid_argument("plan signatures: " + path + " is not signed by " + ca_path +
                                  " (" + X509_verify_cert_error_string(error) + ")");
    }
    char common_name[256] = "";
    X509_NAME_get_text_by_NID(X509_get_subject_name(certificate.get()), NID_commonName,
                              common_name, sizeof common_name);
    if (std::string(common_name) != "dnmpc " + agentIdentity(id)) {
      throw std::invalid_argument("plan signatures: " + path + " names '" + common_name +
                                  "', expected 'dnmpc " + agentIdentity(id) + "'");
    }
    Key key(X509_get_pubkey(certificate.get()));
    if (!key) throw std::invalid_argument("plan signatures: no public key in " + path);
    keys.emplace(id, std::move(key));
  }
  return std::make_unique<OpensslVerifier>(std::move(keys));
}

}  // namespace dnmpc

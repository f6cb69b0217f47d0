#include "test_certs.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cstdio>

namespace skeletonlab::testing {

namespace {

struct KeyCert {
  EVP_PKEY* key = nullptr;
  X509* cert = nullptr;
  ~KeyCert() {
    EVP_PKEY_free(key);
    X509_free(cert);
  }
};

bool AddExt(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext) return false;
  bool ok = X509_add_ext(cert, ext, -1) == 1;
  X509_EXTENSION_free(ext);
  return ok;
}

// A P-256 key and a certificate for `cn`, signed by `issuer` (self-signed when
// null). `kind`: "ca", "server" or "client".
bool MakeCert(const char* cn, const std::string& kind, const KeyCert* issuer, long serial,
              KeyCert* out) {
  out->key = EVP_EC_gen("P-256");
  out->cert = X509_new();
  if (!out->key || !out->cert) return false;
  X509_set_version(out->cert, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(out->cert), serial);
  X509_gmtime_adj(X509_getm_notBefore(out->cert), -3600);
  X509_gmtime_adj(X509_getm_notAfter(out->cert), 30L * 24 * 3600);
  X509_set_pubkey(out->cert, out->key);
  X509_NAME* name = X509_get_subject_name(out->cert);
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("SkeletonLab tests"), -1, -1,
                             0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn),
                             -1, -1, 0);
  X509* issuer_cert = issuer ? issuer->cert : out->cert;
  EVP_PKEY* issuer_key = issuer ? issuer->key : out->key;
  X509_set_issuer_name(out->cert, X509_get_subject_name(issuer_cert));
  bool ok = true;
  if (kind == "ca") {
    ok = ok && AddExt(out->cert, issuer_cert, NID_basic_constraints, "critical,CA:TRUE");
    ok = ok && AddExt(out->cert, issuer_cert, NID_key_usage, "critical,keyCertSign,cRLSign");
  } else {
    ok = ok && AddExt(out->cert, issuer_cert, NID_basic_constraints, "critical,CA:FALSE");
    ok = ok && AddExt(out->cert, issuer_cert, NID_key_usage, "critical,digitalSignature");
    ok = ok && AddExt(out->cert, issuer_cert, NID_ext_key_usage,
                      kind == "server" ? "serverAuth" : "clientAuth");
    if (kind == "server")
      ok = ok && AddExt(out->cert, issuer_cert, NID_subject_alt_name, "DNS:localhost,IP:127.0.0.1");
  }
  ok = ok && AddExt(out->cert, issuer_cert, NID_subject_key_identifier, "hash");
  return ok && X509_sign(out->cert, issuer_key, EVP_sha256()) > 0;
}

bool WritePem(const std::string& path, X509* cert, EVP_PKEY* key) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  bool ok = cert ? PEM_write_X509(f, cert) == 1
                 : PEM_write_PrivateKey(f, key, nullptr, nullptr, 0, nullptr, nullptr) == 1;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

bool WriteTestCerts(const std::string& dir, std::string* error) {
  KeyCert ca, server, client, other_ca, stranger;
  if (!(MakeCert("SkeletonLab test CA", "ca", nullptr, 1, &ca) &&
        MakeCert("localhost", "server", &ca, 2, &server) &&
        MakeCert("alice", "client", &ca, 3, &client) &&
        MakeCert("Other CA", "ca", nullptr, 4, &other_ca) &&
        MakeCert("mallory", "client", &other_ca, 5, &stranger))) {
    *error = "OpenSSL could not make the certificates";
    return false;
  }
  struct Out {
    const char* name;
    X509* cert;
    EVP_PKEY* key;
  };
  for (const Out& o :
       {Out{"ca.pem", ca.cert, nullptr}, Out{"server.pem", server.cert, nullptr},
        Out{"server.key", nullptr, server.key}, Out{"client.pem", client.cert, nullptr},
        Out{"client.key", nullptr, client.key}, Out{"stranger.pem", stranger.cert, nullptr},
        Out{"stranger.key", nullptr, stranger.key}}) {
    if (!WritePem(dir + "/" + o.name, o.cert, o.key)) {
      *error = "cannot write " + dir + "/" + o.name;
      return false;
    }
  }
  return true;
}

}  // namespace skeletonlab::testing

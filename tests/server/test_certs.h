// Test certificates for TLS tests, made with OpenSSL's libcrypto (no openssl
// command needed): a CA, a server certificate for localhost and 127.0.0.1, a
// client certificate from the same CA, and a client certificate from another
// CA. Every key is P-256; certificates are valid from an hour ago for 30 days.
#pragma once

#include <string>

namespace skeletonlab::testing {

// Writes into `dir`: ca.pem, server.pem, server.key, client.pem, client.key,
// stranger.pem, stranger.key (PEM). False with *error set when OpenSSL or the
// file system fails.
bool WriteTestCerts(const std::string& dir, std::string* error);

}  // namespace skeletonlab::testing

// Authentication by bearer tokens: the auth file, token hashing, and the
// Identity that checks the `authorization: Bearer <token>` metadata of every
// call.
//
// The auth file holds one user a line, `NAME sha256:SALT:HASH`:
//   NAME  1-64 characters of [A-Za-z0-9._@-] (ValidUserName)
//   SALT  16 random bytes, hex
//   HASH  SHA-256 of SALT's bytes followed by the token's secret, hex
// Blank lines and lines starting with '#' are ignored. The file holds no
// token: a token is shown once, when `skeletonlab-server add-user` makes it.
//
// A token is `skl1.NAME.SECRET` with SECRET 32 random bytes in base64url (43
// characters). The name lets the server find the entry without trying every
// salt; the secret is compared through its salted hash in constant time
// (CRYPTO_memcmp), and an unknown name costs the same hash and compare as a
// known one. One SHA-256 is enough: a 256-bit random secret cannot be guessed,
// so a slow password hash would add cost and no safety.
//
// Errors: parsing refuses a malformed file with INVALID_ARGUMENT naming the
// line (WithLine); a missing file is NOT_FOUND; authentication failures are
// UNAUTHENTICATED with the same message for an unknown user and a wrong
// secret. No function here logs or returns a token except MakeToken/AddUser.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "call_context.h"
#include "skeletonlab/status.h"

namespace skeletonlab::server {

// One user's entry: the salt and the salted hash of their token's secret.
struct AuthEntry {
  std::string salt;  // raw bytes (16)
  std::string hash;  // raw SHA-256 (32 bytes)
};

// The users of an auth file, by name.
using AuthTable = std::map<std::string, AuthEntry, std::less<>>;

// Parses the text of an auth file. INVALID_ARGUMENT with the 1-based line for a
// bad name, a bad hash field, or a name given twice (reason BAD_AUTH_FILE).
StatusOr<AuthTable> ParseAuthFile(std::string_view text);
// The file's text for `table`, one line per user in name order, with a header
// comment.
std::string FormatAuthFile(const AuthTable& table);

// A new token for `user` and its entry. INVALID_ARGUMENT for a bad user name.
// INTERNAL when the system's random source fails.
struct NewToken {
  std::string token;
  AuthEntry entry;
};
StatusOr<NewToken> MakeToken(const std::string& user);

// The user a token belongs to. UNAUTHENTICATED for a malformed token, an
// unknown user or a wrong secret (one message for all three).
StatusOr<std::string> VerifyToken(const AuthTable& table, std::string_view token);

// The token of an `authorization` metadata value ("Bearer <token>", scheme
// case-insensitive). UNAUTHENTICATED when the value has another form.
StatusOr<std::string_view> BearerToken(std::string_view authorization);

// Adds `user` to the auth file at `path` (created with mode 0600 when absent)
// and returns the new token. With `replace`, an existing entry gets a new token
// (the old one stops working); without, ALREADY_EXISTS. The file is rewritten
// atomically (a temporary file renamed over it) under an exclusive lock on
// PATH.lock, so concurrent add-user commands do not lose entries. Errors of the
// file system are FAILED_PRECONDITION naming the path.
StatusOr<std::string> AddUser(const std::string& path, const std::string& user, bool replace);
// Removes `user` from the auth file (their token stops working). NOT_FOUND when
// absent; otherwise as AddUser.
Status RemoveUser(const std::string& path, const std::string& user);
// Reads and parses the auth file at `path`. NOT_FOUND when it does not exist;
// FAILED_PRECONDITION when it cannot be read; INVALID_ARGUMENT as ParseAuthFile.
StatusOr<AuthTable> ReadAuthFile(const std::string& path);

// The Identity of a server with an auth file: every call needs
// `authorization: Bearer <token>`; the x-skeletonlab-user metadata is ignored.
// The file is re-read when it changes (checked at most once per
// `recheck_interval` by calls, and by Reload), so add-user and remove-user
// take effect without a restart; a file that became malformed is logged and
// the previous users are kept.
//
// Revocation: a reload that drops a user or changes their entry (a new token
// from `add-user --replace`) revokes their credentials: calls with the old
// token are refused from then on, and the streams that registered with
// WatchCredentials are told at once, so that they end instead of outliving the
// token. The server calls Reload every `recheck_interval`, so a revocation
// reaches open streams within that interval even when no call comes in.
//
// Thread-safety: all methods are thread-safe; a call takes a mutex only for
// copying a shared pointer to the table (and a stream, for registering).
class AuthIdentity final : public Identity {
 public:
  // NOT_FOUND, FAILED_PRECONDITION or INVALID_ARGUMENT as ReadAuthFile.
  static StatusOr<std::unique_ptr<AuthIdentity>> Open(
      std::string path, std::chrono::milliseconds recheck_interval = std::chrono::seconds(1));

  // UNAUTHENTICATED without the metadata or with a bad token.
  StatusOr<std::string> UserOf(const grpc::ServerContextBase& context) const override;
  bool KnowsUser(const std::string& name) const override;
  bool authenticates() const override { return true; }
  StatusOr<std::unique_ptr<CredentialWatch>> WatchCredentials(
      const grpc::ServerContextBase& context, const std::string& user,
      std::function<void()> on_revoke) const override;
  // WatchCredentials for the token itself (the bearer token of the call).
  StatusOr<std::unique_ptr<CredentialWatch>> WatchToken(std::string_view token,
                                                        const std::string& user,
                                                        std::function<void()> on_revoke) const;
  // Re-reads the file now when it changed, whenever it was last checked, and
  // revokes what the change revoked.
  void Reload() const;
  std::size_t user_count() const;
  // The registered stream watches (tests).
  std::size_t watch_count() const;
  std::chrono::milliseconds recheck_interval() const { return recheck_interval_; }

 private:
  class Watch;
  struct FileStamp {
    dev_t dev = 0;
    ino_t ino = 0;
    off_t size = 0;
    std::int64_t mtime_ns = 0;
    bool operator==(const FileStamp&) const = default;
  };
  AuthIdentity(std::string path, std::chrono::milliseconds recheck_interval)
      : path_(std::move(path)), recheck_interval_(recheck_interval) {}
  static bool Stamp(const std::string& path, FileStamp* out);
  // The current table, re-read first when the check is due (or `force`).
  // Revokes the credentials the re-read dropped.
  std::shared_ptr<const AuthTable> Current(bool force = false) const;
  // REQUIRES: mu_ held. Re-reads the file when it changed; adds to *revoked
  // the users whose entry the new table dropped or changed.
  void ReloadLocked(std::vector<std::string>* revoked) const;
  // Runs and unregisters the watches of `users`. REQUIRES: no lock held.
  void Revoke(const std::vector<std::string>& users) const;
  void Unwatch(const std::string& user, std::uint64_t id) const;

  const std::string path_;
  const std::chrono::milliseconds recheck_interval_;
  mutable std::mutex mu_;
  // Guarded by mu_:
  mutable std::shared_ptr<const AuthTable> table_;
  mutable FileStamp stamp_;
  mutable std::chrono::steady_clock::time_point next_check_;
  mutable std::mutex watch_mu_;
  // Guarded by watch_mu_: the revocation callbacks of open streams, by user
  // and registration id.
  mutable std::map<std::string, std::map<std::uint64_t, std::function<void()>>, std::less<>>
      watches_;
  mutable std::uint64_t next_watch_ = 1;
};

}  // namespace skeletonlab::server

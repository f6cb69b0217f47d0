#include "auth.h"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "log.h"

namespace skeletonlab::server {
namespace {

constexpr std::size_t kSaltBytes = 16;
constexpr std::size_t kSecretBytes = 32;
constexpr std::size_t kHashBytes = 32;
constexpr std::string_view kTokenPrefix = "skl1.";
constexpr std::string_view kScheme = "sha256:";

std::string Hex(std::string_view bytes) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (unsigned char c : bytes) {
    out.push_back(kDigits[c >> 4]);
    out.push_back(kDigits[c & 15]);
  }
  return out;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool Unhex(std::string_view hex, std::size_t bytes, std::string* out) {
  if (hex.size() != bytes * 2) return false;
  out->clear();
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    int hi = HexDigit(hex[i]), lo = HexDigit(hex[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out->push_back(static_cast<char>(hi * 16 + lo));
  }
  return true;
}

std::string Base64Url(std::string_view bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (unsigned char c : bytes) {
    acc = (acc << 8) | c;
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      out.push_back(kAlphabet[(acc >> bits) & 63]);
    }
  }
  if (bits > 0) out.push_back(kAlphabet[(acc << (6 - bits)) & 63]);
  return out;
}

// SHA-256 of salt || secret.
std::string SaltedHash(std::string_view salt, std::string_view secret) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
            EVP_DigestUpdate(ctx, salt.data(), salt.size()) == 1 &&
            EVP_DigestUpdate(ctx, secret.data(), secret.size()) == 1 &&
            EVP_DigestFinal_ex(ctx, md, &len) == 1;
  EVP_MD_CTX_free(ctx);
  SKL_CHECK(ok && len == kHashBytes);
  return std::string(reinterpret_cast<const char*>(md), len);
}

StatusOr<std::string> RandomBytes(std::size_t n) {
  std::string out(n, '\0');
  if (RAND_bytes(reinterpret_cast<unsigned char*>(out.data()), static_cast<int>(n)) != 1)
    return Status::Internal("the system's random source failed");
  return out;
}

Status Unauthenticated() {
  return Status(StatusCode::kUnauthenticated,
                "the token is not valid: pass `authorization: Bearer <token>` with a token from "
                "`skeletonlab-server add-user`")
      .WithReason("BAD_TOKEN");
}

Status FileError(const std::string& what, const std::string& path) {
  return Status::FailedPrecondition(what + " " + path + ": " + std::strerror(errno))
      .WithReason("AUTH_FILE");
}

// An exclusive lock on PATH.lock for the life of the object.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : path_(path + ".lock") {
    fd_ = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd_ >= 0 && flock(fd_, LOCK_EX) != 0) {
      close(fd_);
      fd_ = -1;
    }
  }
  ~FileLock() {
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Reads the table for a change, or an empty one when the file does not exist.
StatusOr<AuthTable> ReadForUpdate(const std::string& path) {
  StatusOr<AuthTable> t = ReadAuthFile(path);
  if (!t.ok() && t.status().code() == StatusCode::kNotFound) return AuthTable{};
  return t;
}

// Writes the table to a temporary file beside `path` and renames it over.
Status WriteAtomically(const std::string& path, const AuthTable& table) {
  std::string tmp = path + ".tmp";
  int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return FileError("cannot write", tmp);
  std::string text = FormatAuthFile(table);
  std::size_t done = 0;
  while (done < text.size()) {
    ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Status st = FileError("cannot write", tmp);
      close(fd);
      unlink(tmp.c_str());
      return st;
    }
    done += static_cast<std::size_t>(n);
  }
  if (fsync(fd) != 0 || close(fd) != 0) {
    Status st = FileError("cannot write", tmp);
    unlink(tmp.c_str());
    return st;
  }
  if (rename(tmp.c_str(), path.c_str()) != 0) {
    Status st = FileError("cannot replace", path);
    unlink(tmp.c_str());
    return st;
  }
  return Status::Ok();
}

// The bearer token of a call. UNAUTHENTICATED without one, or with two.
StatusOr<std::string_view> TokenOf(const grpc::ServerContextBase& context) {
  const auto& md = context.client_metadata();
  auto it = md.find("authorization");
  if (it == md.end())
    return Status(StatusCode::kUnauthenticated,
                  "this server needs a token: pass `authorization: Bearer <token>` (the CLI's "
                  "--token, $SKELETONLAB_TOKEN)")
        .WithReason("NO_TOKEN");
  if (md.count("authorization") > 1) return Unauthenticated();
  return BearerToken(std::string_view(it->second.data(), it->second.size()));
}

}  // namespace

StatusOr<AuthTable> ParseAuthFile(std::string_view text) {
  AuthTable table;
  std::int64_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') {
      if (end == text.size()) break;
      continue;
    }
    line = line.substr(first);
    std::size_t last = line.find_last_not_of(" \t");
    line = line.substr(0, last + 1);
    auto bad = [&](const std::string& why) {
      return Status::InvalidArgument("auth file line " + std::to_string(line_no) + ": " + why)
          .WithReason("BAD_AUTH_FILE")
          .WithLine(line_no);
    };
    std::size_t space = line.find_first_of(" \t");
    if (space == std::string_view::npos) return bad("expected `NAME sha256:SALT:HASH`");
    std::string name(line.substr(0, space));
    std::string_view field = line.substr(line.find_first_not_of(" \t", space));
    if (!ValidUserName(name)) return bad("a user name has 1-64 of A-Z a-z 0-9 . _ @ -");
    if (field.find_first_of(" \t") != std::string_view::npos)
      return bad("expected `NAME sha256:SALT:HASH`");
    if (field.substr(0, kScheme.size()) != kScheme) return bad("the hash must start with sha256:");
    field.remove_prefix(kScheme.size());
    std::size_t colon = field.find(':');
    AuthEntry e;
    if (colon == std::string_view::npos || !Unhex(field.substr(0, colon), kSaltBytes, &e.salt) ||
        !Unhex(field.substr(colon + 1), kHashBytes, &e.hash))
      return bad("the hash field is sha256:<32 hex digits>:<64 hex digits>");
    if (!table.emplace(name, std::move(e)).second) return bad("user " + name + " is given twice");
    if (end == text.size()) break;
  }
  return table;
}

std::string FormatAuthFile(const AuthTable& table) {
  std::string out =
      "# skeletonlab-server users: NAME sha256:SALT:SHA256(SALT+SECRET)\n"
      "# Managed with `skeletonlab-server add-user` and `remove-user`; holds no tokens.\n";
  for (const auto& [name, e] : table)
    out += name + " " + std::string(kScheme) + Hex(e.salt) + ":" + Hex(e.hash) + "\n";
  return out;
}

StatusOr<NewToken> MakeToken(const std::string& user) {
  if (!ValidUserName(user))
    return Status::InvalidArgument("a user name has 1-64 of A-Z a-z 0-9 . _ @ -")
        .WithReason("BAD_USER_NAME");
  SKL_ASSIGN_OR_RETURN(std::string secret_bytes, RandomBytes(kSecretBytes));
  NewToken t;
  SKL_ASSIGN_OR_RETURN(t.entry.salt, RandomBytes(kSaltBytes));
  std::string secret = Base64Url(secret_bytes);
  t.entry.hash = SaltedHash(t.entry.salt, secret);
  t.token = std::string(kTokenPrefix) + user + "." + secret;
  return t;
}

StatusOr<std::string> VerifyToken(const AuthTable& table, std::string_view token) {
  // An entry that matches nothing, so that an unknown user costs the same work.
  static const AuthEntry kDummy{std::string(kSaltBytes, '\0'), std::string(kHashBytes, '\xff')};
  std::string_view name, secret;
  bool well_formed = false;
  if (token.substr(0, kTokenPrefix.size()) == kTokenPrefix) {
    std::string_view rest = token.substr(kTokenPrefix.size());
    std::size_t dot = rest.rfind('.');
    if (dot != std::string_view::npos && dot > 0 && dot + 1 < rest.size()) {
      name = rest.substr(0, dot);
      secret = rest.substr(dot + 1);
      well_formed = true;
    }
  }
  const AuthEntry* entry = &kDummy;
  bool known = false;
  if (well_formed) {
    auto it = table.find(name);
    if (it != table.end()) {
      entry = &it->second;
      known = true;
    }
  }
  std::string hash = SaltedHash(entry->salt, secret);
  bool match = CRYPTO_memcmp(hash.data(), entry->hash.data(), kHashBytes) == 0;
  if (!(well_formed && known && match)) return Unauthenticated();
  return std::string(name);
}

StatusOr<std::string_view> BearerToken(std::string_view value) {
  constexpr std::string_view kBearer = "bearer ";
  if (value.size() <= kBearer.size()) return Unauthenticated();
  for (std::size_t i = 0; i < kBearer.size(); ++i) {
    char c = value[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != kBearer[i]) return Unauthenticated();
  }
  std::string_view token = value.substr(kBearer.size());
  std::size_t first = token.find_first_not_of(' ');
  if (first == std::string_view::npos) return Unauthenticated();
  token.remove_prefix(first);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  return token;
}

StatusOr<AuthTable> ReadAuthFile(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return Status::NotFound("no auth file " + path).WithReason("AUTH_FILE");
    return FileError("cannot read the auth file", path);
  }
  if (!S_ISREG(st.st_mode))
    return Status::FailedPrecondition("the auth file " + path + " is not a regular file")
        .WithReason("AUTH_FILE");
  std::ifstream in(path, std::ios::binary);
  if (!in) return FileError("cannot read the auth file", path);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return FileError("cannot read the auth file", path);
  return ParseAuthFile(s.str());
}

StatusOr<std::string> AddUser(const std::string& path, const std::string& user, bool replace) {
  if (!ValidUserName(user))
    return Status::InvalidArgument("a user name has 1-64 of A-Z a-z 0-9 . _ @ -")
        .WithReason("BAD_USER_NAME");
  FileLock lock(path);
  if (!lock.ok()) return FileError("cannot lock", lock.path());
  SKL_ASSIGN_OR_RETURN(AuthTable table, ReadForUpdate(path));
  if (table.count(user) && !replace)
    return Status::AlreadyExists("user " + user +
                                 " exists; pass --replace to give them a new token")
        .WithReason("USER_EXISTS");
  SKL_ASSIGN_OR_RETURN(NewToken t, MakeToken(user));
  table[user] = t.entry;
  SKL_RETURN_IF_ERROR(WriteAtomically(path, table));
  return t.token;
}

Status RemoveUser(const std::string& path, const std::string& user) {
  FileLock lock(path);
  if (!lock.ok()) return FileError("cannot lock", lock.path());
  SKL_ASSIGN_OR_RETURN(AuthTable table, ReadAuthFile(path));
  if (table.erase(user) == 0)
    return Status::NotFound("no user " + user + " in " + path).WithReason("UNKNOWN_USER");
  return WriteAtomically(path, table);
}

StatusOr<std::unique_ptr<AuthIdentity>> AuthIdentity::Open(std::string path,
                                                           std::chrono::milliseconds recheck) {
  std::unique_ptr<AuthIdentity> id(new AuthIdentity(std::move(path), recheck));
  FileStamp stamp;
  Stamp(id->path_, &stamp);
  SKL_ASSIGN_OR_RETURN(AuthTable table, ReadAuthFile(id->path_));
  id->table_ = std::make_shared<const AuthTable>(std::move(table));
  id->stamp_ = stamp;
  id->next_check_ = std::chrono::steady_clock::now() + recheck;
  return id;
}

bool AuthIdentity::Stamp(const std::string& path, FileStamp* out) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return false;
  out->dev = st.st_dev;
  out->ino = st.st_ino;
  out->size = st.st_size;
  out->mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  return true;
}

std::shared_ptr<const AuthTable> AuthIdentity::Current(bool force) const {
  auto now = std::chrono::steady_clock::now();
  std::vector<std::string> revoked;
  std::shared_ptr<const AuthTable> table;
  {
    std::lock_guard lock(mu_);
    if (force || now >= next_check_) {
      next_check_ = now + recheck_interval_;
      ReloadLocked(&revoked);
    }
    table = table_;
  }
  // The new table is in place before anyone is told: a stream that registers
  // from now on is checked against it (WatchToken), one registered before is
  // in watches_.
  if (!revoked.empty()) Revoke(revoked);
  return table;
}

void AuthIdentity::ReloadLocked(std::vector<std::string>* revoked) const {
  FileStamp stamp;
  if (!Stamp(path_, &stamp)) {
    // A missing file is a mistake of the operator: keep the users, say so.
    Log(LogLevel::kError, "auth file unavailable; keeping the previous users",
        {{"path", path_}, {"error", std::strerror(errno)}});
    return;
  }
  if (stamp == stamp_) return;
  StatusOr<AuthTable> t = ReadAuthFile(path_);
  stamp_ = stamp;
  if (!t.ok()) {
    Log(LogLevel::kError, "auth file unreadable; keeping the previous users",
        {{"path", path_}, {"error", t.status().ToString()}});
    return;
  }
  auto table = std::make_shared<const AuthTable>(std::move(t).value());
  // A user whose entry went or changed (a new salt and hash: a new token) lost
  // the credentials they had.
  for (const auto& [name, entry] : *table_) {
    auto it = table->find(name);
    if (it == table->end() || it->second.salt != entry.salt || it->second.hash != entry.hash)
      revoked->push_back(name);
  }
  table_ = std::move(table);
  Log(LogLevel::kInfo, "auth file reloaded",
      {{"path", path_},
       {"users", std::to_string(table_->size())},
       {"revoked", std::to_string(revoked->size())}});
}

void AuthIdentity::Reload() const { Current(/*force=*/true); }

void AuthIdentity::Revoke(const std::vector<std::string>& users) const {
  std::vector<std::function<void()>> calls;
  {
    std::lock_guard lock(watch_mu_);
    for (const std::string& user : users) {
      auto it = watches_.find(user);
      if (it == watches_.end()) continue;
      for (auto& [id, on_revoke] : it->second) calls.push_back(std::move(on_revoke));
      watches_.erase(it);
    }
  }
  if (calls.empty()) return;
  std::string names;
  for (const std::string& user : users) names += (names.empty() ? "" : ",") + user;
  Log(LogLevel::kInfo, "credentials revoked; ending their streams",
      {{"users", names}, {"streams", std::to_string(calls.size())}});
  for (const auto& on_revoke : calls) on_revoke();
}

// A registration in watches_, removed when it goes.
class AuthIdentity::Watch final : public CredentialWatch {
 public:
  Watch(const AuthIdentity* identity, std::string user, std::uint64_t id)
      : identity_(identity), user_(std::move(user)), id_(id) {}
  ~Watch() override { identity_->Unwatch(user_, id_); }

 private:
  const AuthIdentity* const identity_;
  const std::string user_;
  const std::uint64_t id_;
};

void AuthIdentity::Unwatch(const std::string& user, std::uint64_t id) const {
  std::lock_guard lock(watch_mu_);
  auto it = watches_.find(user);
  if (it == watches_.end()) return;  // revoked already
  it->second.erase(id);
  if (it->second.empty()) watches_.erase(it);
}

std::size_t AuthIdentity::watch_count() const {
  std::lock_guard lock(watch_mu_);
  std::size_t n = 0;
  for (const auto& [user, watches] : watches_) n += watches.size();
  return n;
}

StatusOr<std::unique_ptr<CredentialWatch>> AuthIdentity::WatchToken(
    std::string_view token, const std::string& user, std::function<void()> on_revoke) const {
  std::unique_ptr<CredentialWatch> watch;
  {
    std::lock_guard lock(watch_mu_);
    std::uint64_t id = next_watch_++;
    watches_[user].emplace(id, std::move(on_revoke));
    watch = std::make_unique<Watch>(this, user, id);
  }
  // Registered first, checked second: a revocation after this check finds the
  // registration; one before it fails the check. Either way nothing is missed.
  StatusOr<std::string> now = VerifyToken(*Current(), token);
  if (!now.ok() || *now != user) return CredentialsRevoked();  // `watch` unregisters
  return watch;
}

StatusOr<std::unique_ptr<CredentialWatch>> AuthIdentity::WatchCredentials(
    const grpc::ServerContextBase& context, const std::string& user,
    std::function<void()> on_revoke) const {
  StatusOr<std::string_view> token = TokenOf(context);
  if (!token.ok()) return CredentialsRevoked();
  return WatchToken(*token, user, std::move(on_revoke));
}

StatusOr<std::string> AuthIdentity::UserOf(const grpc::ServerContextBase& context) const {
  SKL_ASSIGN_OR_RETURN(std::string_view token, TokenOf(context));
  std::shared_ptr<const AuthTable> table = Current();
  return VerifyToken(*table, token);
}

bool AuthIdentity::KnowsUser(const std::string& name) const { return Current()->count(name) > 0; }

std::size_t AuthIdentity::user_count() const { return Current()->size(); }

}  // namespace skeletonlab::server

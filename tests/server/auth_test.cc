// The auth file and tokens (server/auth.h): parsing and formatting, tokens
// that verify and tokens that do not, the bearer header, add-user and
// remove-user on a real file, and reloading a changed file.
#include "auth.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <map>
#include <set>
#include <thread>

#include "security_test_util.h"
#include "server_test_util.h"

namespace skeletonlab::server {
namespace {

using ::skeletonlab::testing::ReadFileText;
using ::skeletonlab::testing::TempDir;
using ::skeletonlab::testing::WriteFileText;

AuthTable TableWith(const std::string& user, std::string* token) {
  StatusOr<NewToken> t = MakeToken(user);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  *token = t->token;
  AuthTable table;
  table[user] = t->entry;
  return table;
}

TEST(AuthTest, TokenVerifiesForItsUserOnly) {
  std::string alice_token, bob_token;
  AuthTable table = TableWith("alice", &alice_token);
  AuthTable bob = TableWith("bob", &bob_token);
  table.insert(*bob.begin());
  StatusOr<std::string> a = VerifyToken(table, alice_token);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(*a, "alice");
  StatusOr<std::string> b = VerifyToken(table, bob_token);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(*b, "bob");
  // Alice's secret under Bob's name: refused.
  std::string swapped = "skl1.bob." + alice_token.substr(alice_token.rfind('.') + 1);
  EXPECT_EQ(VerifyToken(table, swapped).status().code(), StatusCode::kUnauthenticated);
}

TEST(AuthTest, RefusesAlteredTruncatedAndMalformedTokensWithOneMessage) {
  std::string token;
  AuthTable table = TableWith("alice", &token);
  std::string altered = token;
  altered.back() = altered.back() == 'A' ? 'B' : 'A';
  std::vector<std::string> bad = {altered,
                                  token.substr(0, token.size() - 1),
                                  token + "x",
                                  "",
                                  "skl1.",
                                  "skl1.alice.",
                                  "skl1..secret",
                                  "alice",
                                  "skl2" + token.substr(4),
                                  "skl1.carol" + token.substr(token.rfind('.'))};
  std::set<std::string> messages;
  for (const std::string& t : bad) {
    StatusOr<std::string> r = VerifyToken(table, t);
    EXPECT_EQ(r.status().code(), StatusCode::kUnauthenticated) << t;
    messages.insert(r.status().message());
  }
  // An unknown user and a wrong secret read the same.
  EXPECT_EQ(messages.size(), 1u);
  // The message never echoes the token.
  EXPECT_EQ(messages.begin()->find(token.substr(token.rfind('.') + 1)), std::string::npos);
}

TEST(AuthTest, TokensAreFreshAndCarryTheirUser) {
  std::set<std::string> tokens;
  for (int i = 0; i < 50; ++i) {
    StatusOr<NewToken> t = MakeToken("user.name@example-1");
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->token.rfind("skl1.user.name@example-1.", 0), 0u) << t->token;
    EXPECT_EQ(t->token.size(), std::string("skl1.user.name@example-1.").size() + 43);
    EXPECT_EQ(t->entry.salt.size(), 16u);
    EXPECT_EQ(t->entry.hash.size(), 32u);
    tokens.insert(t->token);
  }
  EXPECT_EQ(tokens.size(), 50u);
  EXPECT_EQ(MakeToken("no spaces").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeToken("").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeToken(std::string(65, 'a')).status().code(), StatusCode::kInvalidArgument);
}

TEST(AuthTest, FileRoundTripsAndHoldsNoToken) {
  std::string t1, t2;
  AuthTable table = TableWith("alice", &t1);
  AuthTable other = TableWith("bob", &t2);
  table.insert(*other.begin());
  std::string text = FormatAuthFile(table);
  EXPECT_EQ(text.find(t1.substr(t1.rfind('.') + 1)), std::string::npos);
  EXPECT_EQ(text.find(t2.substr(t2.rfind('.') + 1)), std::string::npos);
  StatusOr<AuthTable> parsed = ParseAuthFile(text);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  ASSERT_EQ(parsed->size(), 2u);
  EXPECT_EQ(*VerifyToken(*parsed, t1), "alice");
  EXPECT_EQ(*VerifyToken(*parsed, t2), "bob");
}

TEST(AuthTest, ParseAcceptsCommentsBlankLinesAndCrlf) {
  std::string token;
  AuthTable table = TableWith("alice", &token);
  std::string line = FormatAuthFile(table);
  line = line.substr(line.find("alice"));
  line.pop_back();
  StatusOr<AuthTable> parsed =
      ParseAuthFile("# users\r\n\r\n   \n\t# indented comment\n  " + line + "  \r\n");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(*VerifyToken(*parsed, token), "alice");
  StatusOr<AuthTable> empty = ParseAuthFile("");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST(AuthTest, ParseRefusesMalformedLinesNamingTheLine) {
  std::string salt(32, 'a'), hash(64, 'b');
  std::string good = "alice sha256:" + salt + ":" + hash;
  struct Case {
    std::string text;
    std::int64_t line;
  };
  std::vector<Case> cases = {
      {"alice", 1},
      {"# c\nalice md5:" + salt + ":" + hash, 2},
      {"al ice sha256:" + salt + ":" + hash, 1},
      {"bad/name sha256:" + salt + ":" + hash, 1},
      {"alice sha256:" + salt.substr(2) + ":" + hash, 1},
      {"alice sha256:" + salt + ":" + hash.substr(1), 1},
      {"alice sha256:" + salt + hash, 1},
      {"alice sha256:" + std::string(32, 'g') + ":" + hash, 1},
      {good + "\n\n" + good, 3},
  };
  for (const Case& c : cases) {
    StatusOr<AuthTable> r = ParseAuthFile(c.text);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << c.text;
    EXPECT_EQ(r.status().line(), c.line) << c.text;
    EXPECT_EQ(r.status().reason(), "BAD_AUTH_FILE");
  }
}

TEST(AuthTest, BearerHeader) {
  EXPECT_EQ(*BearerToken("Bearer abc"), "abc");
  EXPECT_EQ(*BearerToken("bearer abc"), "abc");
  EXPECT_EQ(*BearerToken("BEARER   abc  "), "abc");
  for (const char* bad : {"", "Bearer", "Bearer ", "Bearer    ", "Basic abc", "abc", "Bearerabc"})
    EXPECT_EQ(BearerToken(bad).status().code(), StatusCode::kUnauthenticated) << bad;
}

TEST(AuthTest, AddAndRemoveUsersInAFile) {
  TempDir dir;
  std::string path = dir.path() + "/users";
  StatusOr<std::string> alice = AddUser(path, "alice", false);
  ASSERT_TRUE(alice.ok()) << alice.status().ToString();
  struct stat st;
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  StatusOr<std::string> bob = AddUser(path, "bob", false);
  ASSERT_TRUE(bob.ok());
  EXPECT_EQ(AddUser(path, "alice", false).status().code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(AddUser(path, "bad name", false).status().code(), StatusCode::kInvalidArgument);

  StatusOr<AuthTable> table = ReadAuthFile(path);
  ASSERT_TRUE(table.ok());
  EXPECT_EQ(*VerifyToken(*table, *alice), "alice");
  EXPECT_EQ(*VerifyToken(*table, *bob), "bob");
  EXPECT_EQ(ReadFileText(path).find(alice->substr(alice->rfind('.') + 1)), std::string::npos);

  // A renewed token replaces the old one.
  StatusOr<std::string> renewed = AddUser(path, "alice", true);
  ASSERT_TRUE(renewed.ok());
  table = ReadAuthFile(path);
  EXPECT_EQ(VerifyToken(*table, *alice).status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(*VerifyToken(*table, *renewed), "alice");
  EXPECT_EQ(*VerifyToken(*table, *bob), "bob");

  ASSERT_TRUE(RemoveUser(path, "bob").ok());
  EXPECT_EQ(RemoveUser(path, "bob").code(), StatusCode::kNotFound);
  table = ReadAuthFile(path);
  EXPECT_EQ(VerifyToken(*table, *bob).status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(table->size(), 1u);
  EXPECT_EQ(ReadAuthFile(dir.path() + "/absent").status().code(), StatusCode::kNotFound);
  // A directory (or a device) given by mistake is refused, not read.
  EXPECT_EQ(ReadAuthFile(dir.path()).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(ReadAuthFile("/dev/null").status().code(), StatusCode::kFailedPrecondition);
}

TEST(AuthTest, ConcurrentAddUserLosesNoEntry) {
  TempDir dir;
  std::string path = dir.path() + "/users";
  std::vector<std::thread> threads;
  std::vector<std::string> tokens(16);
  for (int i = 0; i < 16; ++i)
    threads.emplace_back([&, i] {
      StatusOr<std::string> t = AddUser(path, "user" + std::to_string(i), false);
      if (t.ok()) tokens[i] = *t;
    });
  for (auto& t : threads) t.join();
  StatusOr<AuthTable> table = ReadAuthFile(path);
  ASSERT_TRUE(table.ok());
  ASSERT_EQ(table->size(), 16u);
  for (int i = 0; i < 16; ++i)
    EXPECT_EQ(*VerifyToken(*table, tokens[i]), "user" + std::to_string(i));
}

TEST(AuthTest, IdentityReloadsAChangedFileAndKeepsUsersOfABrokenOne) {
  TempDir dir;
  std::string path = dir.path() + "/users";
  StatusOr<std::string> alice = AddUser(path, "alice", false);
  ASSERT_TRUE(alice.ok());
  auto identity = AuthIdentity::Open(path, std::chrono::milliseconds(0));
  ASSERT_TRUE(identity.ok()) << identity.status().ToString();
  EXPECT_TRUE((*identity)->KnowsUser("alice"));
  EXPECT_FALSE((*identity)->KnowsUser("bob"));
  ASSERT_TRUE(AddUser(path, "bob", false).ok());
  EXPECT_TRUE((*identity)->KnowsUser("bob"));
  ASSERT_TRUE(RemoveUser(path, "alice").ok());
  EXPECT_FALSE((*identity)->KnowsUser("alice"));
  // A file broken by hand: the previous users stay.
  std::string text = ReadFileText(path);
  WriteFileText(path, text + "this line is not valid\n");
  EXPECT_TRUE((*identity)->KnowsUser("bob"));
  EXPECT_EQ((*identity)->user_count(), 1u);
  EXPECT_EQ(AuthIdentity::Open(path).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AuthIdentity::Open(dir.path() + "/absent").status().code(), StatusCode::kNotFound);
}

// Revocation: a reload that drops a user or renews their token runs the
// watches of exactly those users, once; a watch for credentials that are no
// longer valid is refused; a watch that goes unregisters.
TEST(AuthTest, ReloadRevokesTheWatchesOfRemovedAndRenewedUsers) {
  TempDir dir;
  std::string path = dir.path() + "/users";
  std::map<std::string, std::string> tokens;
  for (const char* name : {"alice", "bob", "carol"}) {
    StatusOr<std::string> t = AddUser(path, name, false);
    ASSERT_TRUE(t.ok()) << t.status().ToString();
    tokens[name] = *t;
  }
  // Checked only by Reload: nothing changes behind the test's back.
  auto identity = AuthIdentity::Open(path, std::chrono::hours(1));
  ASSERT_TRUE(identity.ok()) << identity.status().ToString();
  const AuthIdentity& id = **identity;
  std::map<std::string, int> revoked;
  std::map<std::string, std::unique_ptr<CredentialWatch>> watches;
  for (const auto& [name, token] : tokens) {
    auto w = id.WatchToken(token, name, [&revoked, name = name] { ++revoked[name]; });
    ASSERT_TRUE(w.ok()) << w.status().ToString();
    watches[name] = std::move(w).value();
  }
  EXPECT_EQ(id.watch_count(), 3u);
  // A token that names someone else is not theirs to watch.
  auto wrong = id.WatchToken(tokens["alice"], "bob", [] {});
  EXPECT_EQ(wrong.status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(id.watch_count(), 3u);

  ASSERT_TRUE(RemoveUser(path, "alice").ok());
  StatusOr<std::string> renewed = AddUser(path, "bob", /*replace=*/true);
  ASSERT_TRUE(renewed.ok());
  EXPECT_TRUE(revoked.empty());
  id.Reload();
  EXPECT_EQ(revoked, (std::map<std::string, int>{{"alice", 1}, {"bob", 1}}));
  EXPECT_EQ(id.watch_count(), 1u);
  // Their old credentials cannot be watched any more; bob's new ones can.
  auto old_bob = id.WatchToken(tokens["bob"], "bob", [] {});
  EXPECT_EQ(old_bob.status().code(), StatusCode::kUnauthenticated);
  EXPECT_EQ(old_bob.status().reason(), "CREDENTIALS_REVOKED");
  auto new_bob = id.WatchToken(*renewed, "bob", [&revoked] { ++revoked["bob"]; });
  ASSERT_TRUE(new_bob.ok());
  EXPECT_EQ(id.watch_count(), 2u);
  // A reload without a change, or with a change that revokes no one, tells
  // no one; a broken file keeps the users and revokes nothing.
  id.Reload();
  ASSERT_TRUE(AddUser(path, "dave", false).ok());
  id.Reload();
  WriteFileText(path, ReadFileText(path) + "this line is not valid\n");
  id.Reload();
  EXPECT_EQ(revoked, (std::map<std::string, int>{{"alice", 1}, {"bob", 1}}));
  // A watch that goes unregisters; the revoked ones are gone already.
  watches.clear();
  new_bob->reset();
  EXPECT_EQ(id.watch_count(), 0u);
}

}  // namespace
}  // namespace skeletonlab::server

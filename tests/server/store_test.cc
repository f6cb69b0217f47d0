// The embedded store: one server per data directory, refusal of corrupt and
// newer stores (never a reset).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>

#include "server_test_util.h"
#include "store/store.h"

namespace skeletonlab::testing {
namespace {

TEST(StoreTest, SecondServerOnTheSameDirectoryIsRefused) {
  TempDir dir;
  auto first = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(second.status().message().find("another skeletonlab-server"), std::string::npos);
}

TEST(StoreTest, GarbageStoreIsRefusedAndLeftAlone) {
  TempDir dir;
  std::string db = dir.path() + "/skeletonlab.db";
  {
    std::ofstream f(db, std::ios::binary);
    f << std::string(8192, 'x');
  }
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kDataLoss) << s.status().ToString();
  std::ifstream f(db, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(content, std::string(8192, 'x'));
}

TEST(StoreTest, NewerSchemaIsRefused) {
  TempDir dir;
  {
    auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
    ASSERT_TRUE(s.ok());
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() + "/skeletonlab.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value='99' WHERE key='schema_version'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  auto s = server::OpenSqliteStore(dir.path(), server::SyncMode::kNormal);
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find("newer"), std::string::npos);
}

}  // namespace
}  // namespace skeletonlab::testing

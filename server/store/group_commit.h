// Group commit, shared by the stores: commits that arrive while another is
// being written wait, and the next of them to go writes all that waited in one
// transaction, each in a savepoint of its own so that one record's failure
// fails only its caller. A lone commit never waits: it is written at once,
// alone. Every caller returns only after the transaction holding its record
// committed, so the durability promise is that of one transaction per commit,
// and with a synchronous commit (SQLite's --sync full, PostgreSQL's default)
// the commits of a group share one flush to disk.
//
// Thread-safety: Commit is called from any thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "skeletonlab/status.h"
#include "store/store.h"

namespace skeletonlab::server {

class GroupCommit {
 public:
  // Writes a group: one status per record, in order.
  using Writer =
      std::function<void(const std::vector<const CommitRecord*>& group, std::vector<Status>* out)>;

  // Commits `record` with the others that wait: the caller that finds nobody
  // writing writes the whole group with `write`; the others wait for it.
  // Returns this record's status.
  Status Commit(const CommitRecord& record, const Writer& write);

 private:
  struct Pending {
    const CommitRecord* record;
    Status status = Status::Ok();
    bool done = false;
  };
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Pending*> waiting_;
  bool writing_ = false;
};

// Writes `group` in one transaction: `exec` runs one SQL statement, `begin`
// opens the transaction, `write_one` writes one record's rows. Each record of
// a group of several is in a savepoint, so a record that fails is rolled back
// alone; a failed COMMIT fails them all.
void WriteInOneTransaction(const std::vector<const CommitRecord*>& group, const std::string& begin,
                           const std::function<Status(const std::string&)>& exec,
                           const std::function<Status(const CommitRecord&)>& write_one,
                           std::vector<Status>* out);

}  // namespace skeletonlab::server

#include "store/group_commit.h"

namespace skeletonlab::server {

Status GroupCommit::Commit(const CommitRecord& record, const Writer& write) {
  Pending mine{&record};
  std::unique_lock q(mu_);
  waiting_.push_back(&mine);
  // Wait while another caller writes; it may take this record along.
  cv_.wait(q, [&] { return mine.done || !writing_; });
  if (mine.done) return mine.status;
  writing_ = true;
  std::vector<Pending*> group(waiting_.begin(), waiting_.end());
  waiting_.clear();
  q.unlock();
  std::vector<const CommitRecord*> records;
  records.reserve(group.size());
  for (Pending* p : group) records.push_back(p->record);
  std::vector<Status> statuses(group.size(), Status::Ok());
  write(records, &statuses);
  q.lock();
  writing_ = false;
  for (std::size_t i = 0; i < group.size(); ++i) {
    group[i]->status = statuses[i];
    group[i]->done = true;
  }
  cv_.notify_all();
  return mine.status;
}

void WriteInOneTransaction(const std::vector<const CommitRecord*>& group, const std::string& begin,
                           const std::function<Status(const std::string&)>& exec,
                           const std::function<Status(const CommitRecord&)>& write_one,
                           std::vector<Status>* out) {
  out->assign(group.size(), Status::Ok());
  if (Status st = exec(begin); !st.ok()) {
    out->assign(group.size(), st);
    return;
  }
  bool any = false;
  for (std::size_t i = 0; i < group.size(); ++i) {
    Status st = Status::Ok();
    if (group.size() == 1) {
      st = write_one(*group[i]);
    } else {
      st = exec("SAVEPOINT record");
      if (st.ok()) st = write_one(*group[i]);
      if (st.ok()) {
        st = exec("RELEASE SAVEPOINT record");
      } else {
        exec("ROLLBACK TO SAVEPOINT record").ok();
        exec("RELEASE SAVEPOINT record").ok();
      }
    }
    (*out)[i] = st;
    any = any || st.ok();
  }
  if (!any) {
    exec("ROLLBACK").ok();
    return;
  }
  if (Status end = exec("COMMIT"); !end.ok()) {
    exec("ROLLBACK").ok();
    for (Status& st : *out)
      if (st.ok()) st = end;
  }
}

}  // namespace skeletonlab::server

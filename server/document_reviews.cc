#include "document_reviews.h"

#include <algorithm>
#include <tuple>
#include <unordered_set>

#include "store/records.pb.h"

namespace store_pb = ::skeletonlab::store;

namespace skeletonlab::server {
namespace {

// Whether a node change is one a review mark goes stale for: what a reviewer
// looked at (geometry, type, tags), not flags.
bool ChangesWhatWasReviewed(const NodeChange& c) {
  return c.before.position != c.after.position || c.before.radius != c.after.radius ||
         c.before.type != c.after.type || !(c.before.tags == c.after.tags);
}

// The nodes `edit` changes in a way marks go stale for, sorted and unique.
std::vector<NodeId> ReviewedChanges(const Edit& edit) {
  std::vector<NodeId> out;
  for (const Node& n : edit.removed_nodes) out.push_back(n.id);
  for (const NodeChange& c : edit.changed_nodes)
    if (ChangesWhatWasReviewed(c)) out.push_back(c.after.id);
  for (const Link& l : edit.added_links) out.insert(out.end(), {l.a, l.b});
  for (const Link& l : edit.removed_links) out.insert(out.end(), {l.a, l.b});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

Status DocumentReviews::Load(const std::string& user, const std::string& blob) {
  store_pb::StoredReviews stored;
  if (!stored.ParseFromString(blob))
    return Status(StatusCode::kDataLoss, "the stored review marks of " + user + " are unreadable");
  UserMarks marks;
  for (const store_pb::StoredReviewRun& run : stored.runs()) {
    ReviewMark m;
    m.revision = run.revision();
    m.time_ms = run.time_ms();
    m.stale_revision = run.stale_revision();
    m.stale_by = run.stale_by();
    std::uint64_t id = 0;
    for (std::uint64_t delta : run.node_deltas()) {
      id += delta;
      marks[NodeId{id}] = m;
    }
  }
  if (marks.empty())
    marks_.erase(user);
  else
    marks_[user] = std::move(marks);
  return Status::Ok();
}

std::vector<NodeId> DocumentReviews::Mark(const std::string& user, std::span<const NodeId> nodes,
                                          std::uint64_t revision, std::int64_t now_ms,
                                          UserMarks* after) const {
  auto it = marks_.find(user);
  *after = it == marks_.end() ? UserMarks() : it->second;
  std::vector<NodeId> changed;
  for (NodeId n : nodes) {
    ReviewMark m;
    m.revision = revision;
    m.time_ms = now_ms;
    auto [at, inserted] = after->try_emplace(n, m);
    if (inserted) {
      changed.push_back(n);
    } else if (!at->second.fresh() || at->second.revision != revision) {
      at->second = m;
      changed.push_back(n);
    }
  }
  return changed;
}

std::vector<NodeId> DocumentReviews::Clear(const std::string& user, std::span<const NodeId> nodes,
                                           bool all, UserMarks* after) const {
  auto it = marks_.find(user);
  *after = it == marks_.end() ? UserMarks() : it->second;
  std::vector<NodeId> cleared;
  if (all) {
    for (const auto& [n, m] : *after) cleared.push_back(n);
    after->clear();
    return cleared;
  }
  for (NodeId n : nodes)
    if (after->erase(n)) cleared.push_back(n);
  return cleared;
}

std::map<std::string, UserMarks> DocumentReviews::Staled(const Edit& edit, std::uint64_t revision,
                                                         const std::string& author) const {
  std::map<std::string, UserMarks> out;
  if (marks_.empty()) return out;
  std::vector<NodeId> changed = ReviewedChanges(edit);
  for (const auto& [user, marks] : marks_) {
    UserMarks* copy = nullptr;
    for (NodeId n : changed) {
      auto it = marks.find(n);
      if (it == marks.end() || !it->second.fresh()) continue;
      if (copy == nullptr) copy = &(out[user] = marks);
      ReviewMark& m = (*copy)[n];
      m.stale_revision = revision;
      m.stale_by = author;
    }
  }
  return out;
}

void DocumentReviews::Adopt(std::map<std::string, UserMarks> marks) {
  for (auto& [user, m] : marks) {
    if (m.empty())
      marks_.erase(user);
    else
      marks_[user] = std::move(m);
  }
}

ReviewSummary DocumentReviews::Summary(const Skeleton& s) const {
  ReviewSummary out;
  out.nodes = s.NodeCount();
  auto fraction = [&](std::uint64_t n) {
    return out.nodes == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(out.nodes);
  };
  std::unordered_set<NodeId> any;
  // (user, revision, author) -> nodes, in that order.
  std::map<std::tuple<std::string, std::uint64_t, std::string>, std::vector<NodeId>> stale;
  for (const auto& [user, marks] : marks_) {
    ReviewCoverage c;
    c.user = user;
    for (const auto& [n, m] : marks) {
      if (m.fresh() && s.Contains(n)) {
        ++c.fresh;
        any.insert(n);
      } else {
        ++c.stale;
        stale[{user, m.stale_revision, m.stale_by}].push_back(n);
      }
    }
    c.coverage = fraction(c.fresh);
    out.users.push_back(std::move(c));
  }
  out.any_fresh = any.size();
  out.any = fraction(out.any_fresh);
  for (auto& [key, nodes] : stale)
    out.stale.push_back({std::get<0>(key), std::move(nodes), std::get<2>(key), std::get<1>(key)});
  return out;
}

std::vector<NodeId> DocumentReviews::Uncovered(std::span<const NodeId> candidates,
                                               const std::optional<std::string>& user) const {
  auto fresh_in = [](const UserMarks& marks, NodeId n) {
    auto it = marks.find(n);
    return it != marks.end() && it->second.fresh();
  };
  std::vector<NodeId> out;
  const UserMarks* mine = nullptr;
  if (user) {
    auto it = marks_.find(*user);
    if (it != marks_.end()) mine = &it->second;
  }
  for (NodeId n : candidates) {
    bool covered = false;
    if (user) {
      covered = mine != nullptr && fresh_in(*mine, n);
    } else {
      for (const auto& [u, marks] : marks_)
        if (fresh_in(marks, n)) {
          covered = true;
          break;
        }
    }
    if (!covered) out.push_back(n);
  }
  return out;
}

std::string DocumentReviews::Blob(const UserMarks& marks) {
  if (marks.empty()) return std::string();
  // Marks made together share a run: one revision, time and staleness, and
  // their ids as increasing differences (a whole reviewed skeleton is a few
  // bytes per node).
  std::map<std::tuple<std::uint64_t, std::int64_t, std::uint64_t, std::string>,
           std::vector<NodeId>>
      runs;
  for (const auto& [n, m] : marks)
    runs[{m.revision, m.time_ms, m.stale_revision, m.stale_by}].push_back(n);
  store_pb::StoredReviews stored;
  for (const auto& [key, nodes] : runs) {
    store_pb::StoredReviewRun* run = stored.add_runs();
    run->set_revision(std::get<0>(key));
    run->set_time_ms(std::get<1>(key));
    run->set_stale_revision(std::get<2>(key));
    run->set_stale_by(std::get<3>(key));
    std::uint64_t last = 0;
    for (NodeId n : nodes) {  // increasing: the map's order
      run->add_node_deltas(Value(n) - last);
      last = Value(n);
    }
  }
  return stored.SerializeAsString();
}

std::string DocumentReviews::BlobOf(const std::string& user) const {
  auto it = marks_.find(user);
  return it == marks_.end() ? std::string() : Blob(it->second);
}

}  // namespace skeletonlab::server

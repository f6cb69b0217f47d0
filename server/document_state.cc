#include "document_state.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "commands.h"
#include "convert/convert.h"
#include "convert/text.h"
#include "document_counts.h"
#include "log.h"
#include "skeletonlab/interrupt.h"
#include "skeletonlab/edit/diff.h"
#include "skeletonlab/graph/topology.h"
#include "store/record_codec.h"
#include "store/records.pb.h"
#include "skeletonlab/progress.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::server {

namespace store_pb = ::skeletonlab::store;

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

// The most tags a Document's counts list (Document.tags).
constexpr std::size_t kMaxCountedTags = 256;

void FillCounts(const Skeleton& s, v1::Document* d) {
  d->set_nodes(s.NodeCount());
  d->set_links(s.LinkCount());
  std::size_t components = CountComponents(s);
  d->set_components(components);
  d->set_loops(s.LinkCount() + components - s.NodeCount());
  d->set_branches(CountBranches(s).total());
  KindCounts k = CountKinds(s);
  v1::KindCounts* kc = d->mutable_kinds();
  kc->set_leaf(k.leaf);
  kc->set_joint(k.joint);
  kc->set_branching(k.branching);
  kc->set_articulation(k.articulation);
  kc->set_isolated(k.isolated);
  // Annotations: nodes per type (only the types present), per tag (the
  // kMaxCountedTags most used, so that a document with very many distinct
  // tags still fits a reply), locked.
  auto* types = d->mutable_types();
  types->clear();
  d->mutable_tags()->clear();
  std::unordered_map<std::string, std::uint64_t> tags;
  std::uint64_t locked = 0;
  s.ForEachNode([&](const Node& n) {
    ++(*types)[n.type];
    for (const std::string& t : n.tags.items()) ++tags[t];
    locked += n.locked ? 1 : 0;
  });
  d->set_locked(locked);
  d->set_distinct_tags(tags.size());
  std::vector<std::pair<std::uint64_t, const std::string*>> order;
  order.reserve(tags.size());
  for (const auto& [tag, count] : tags) order.emplace_back(count, &tag);
  const std::size_t shown = std::min(order.size(), kMaxCountedTags);
  std::partial_sort(order.begin(), order.begin() + shown, order.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : *x.second < *y.second;
  });
  for (std::size_t i = 0; i < shown; ++i) (*d->mutable_tags())[*order[i].second] = order[i].first;
}

// The call's interruption check, its refusals saying what became of the work.
std::function<Status()> StopCheck(const LongCall* call, const char* outcome) {
  if (call == nullptr || !call->check) return nullptr;
  return [check = call->check, outcome]() -> Status {
    Status st = check();
    if (st.ok()) return st;
    return Status(st.code(), st.message() + "; " + outcome).WithReason(st.reason());
  };
}

// Edits larger than this release memory when they are done with.
constexpr std::size_t kLargeEditNodes = 100'000;

std::size_t EditSize(const Edit& e) {
  return e.added_nodes.size() + e.removed_nodes.size() + e.changed_nodes.size() +
         e.added_links.size() + e.removed_links.size();
}

std::string JoinOps(const std::vector<std::string>& ops) {
  std::string out;
  for (const std::string& o : ops) {
    if (!out.empty()) out += "+";
    out += o;
  }
  return out;
}

}  // namespace

void ReleaseMemorySoon(WorkPool* pool) {
  static std::atomic<std::int64_t> last_ms{0};
  std::int64_t now = NowMs();
  std::int64_t last = last_ms.load();
  if (now - last < 1000 || !last_ms.compare_exchange_strong(last, now)) return;
  // A little later: the reply (which holds the delta too) goes once it is sent.
  auto trim = [] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    malloc_trim(0);
  };
  if (pool) {
    pool->Post(trim);
  } else {
    trim();
  }
}


DocumentState::CommitDelta::CommitDelta(const Edit& edit) {
  ToProto(edit, &message);
  blob = message.SerializeAsString();
}

DocumentState::DocumentState(ServerShared* shared, std::string id)
    : shared_(shared), id_(std::move(id)), sequence_(shared->pool) {}

StatusOr<std::shared_ptr<DocumentState>> DocumentState::Create(ServerShared* shared,
                                                               std::string id, std::string name,
                                                               std::string owner,
                                                               Skeleton skeleton, std::string kind,
                                                               std::string mesh_id) {
  if (skeleton.NodeCount() > shared->max_nodes)
    return Status::ResourceExhausted("the document would have " +
                                     std::to_string(skeleton.NodeCount()) +
                                     " nodes; the limit is " + std::to_string(shared->max_nodes))
        .WithReason("TOO_MANY_NODES");
  std::shared_ptr<DocumentState> d(new DocumentState(shared, id));
  std::int64_t now = NowMs();
  d->row_.id = id;
  d->row_.name = std::move(name);
  d->row_.owner = owner;
  d->row_.create_time_ms = now;
  d->row_.update_time_ms = now;
  d->row_.revision = 0;
  d->row_.mesh = mesh_id;
  d->row_.nodes = skeleton.NodeCount();
  d->doc_ = Document(std::move(skeleton), 0, d->DocOptions());
  // The listing's counts and the first snapshot both read the whole skeleton:
  // a large one's are computed side by side (nobody else has d yet).
  auto count = [&d] {
    std::shared_lock lock(d->state_mu_);
    d->row_.counts = CountsFromProto(d->CountsLocked());
  };
  std::thread counting;
  if (d->doc_.skeleton().NodeCount() >= 100'000) counting = std::thread(count);
  else count();
  std::string snapshot = d->SnapshotBlob();
  if (counting.joinable()) counting.join();
  if (!mesh_id.empty()) {
    SKL_ASSIGN_OR_RETURN(d->mesh_, shared->load_mesh(mesh_id));
  }
  RevisionRow first;
  first.revision = 0;
  first.author = owner;
  first.time_ms = now;
  first.op = kind;
  first.kind = kind;
  first.summary = Counted(d->doc_.skeleton().NodeCount(), "node", "nodes") + ", " +
                  Counted(d->doc_.skeleton().LinkCount(), "link", "links");
  first.delta = DeltaBlob(Edit{});
  SKL_RETURN_IF_ERROR(shared->store->CreateDocument(d->row_, first, snapshot));
  return d;
}

StatusOr<std::shared_ptr<DocumentState>> DocumentState::Load(ServerShared* shared,
                                                             const std::string& id) {
  SKL_ASSIGN_OR_RETURN(LoadedDocument loaded, shared->store->LoadDocument(id));
  std::shared_ptr<DocumentState> d(new DocumentState(shared, id));
  d->row_ = loaded.row;
  SKL_ASSIGN_OR_RETURN(SnapshotRecord snap,
                       ParseSnapshot(loaded.snapshot, "the snapshot of document " + id));
  Skeleton skeleton = std::move(snap.skeleton);
  // Authorship records: from the snapshot, then from every later revision.
  std::unordered_map<NodeId, LastChange> node_changes;
  std::unordered_map<Link, LastChange, LinkHash> link_changes;
  for (auto& [n, lc] : snap.node_changes) node_changes[n] = std::move(lc);
  for (auto& [l, lc] : snap.link_changes) link_changes[l] = std::move(lc);
  for (const RevisionRow& rev : loaded.revisions) {
    SKL_ASSIGN_OR_RETURN(Edit e, ParseDelta(rev.delta));
    Status st = Apply(e, &skeleton);
    if (!st.ok())
      return Status(StatusCode::kDataLoss, "revision " + std::to_string(rev.revision) +
                                               " of document " + id +
                                               " does not apply: " + st.message());
    LastChange lc{rev.author, rev.revision};
    for (NodeId n : TouchedNodes(e)) node_changes[n] = lc;
    for (const Link& l : e.added_links) link_changes[l] = lc;
    for (const Link& l : e.removed_links) link_changes[l] = lc;
    d->bytes_since_snapshot_ += rev.delta.size();
  }
  d->doc_ = Document(std::move(skeleton), loaded.row.revision, d->DocOptions());
  HistoryData data;
  SKL_RETURN_IF_ERROR(d->stacks_.Load(loaded.stacks, &data));
  for (auto& [n, lc] : node_changes) data.node_changes.emplace_back(n, lc);
  for (auto& [l, lc] : link_changes) data.link_changes.emplace_back(l, lc);
  std::sort(data.node_changes.begin(), data.node_changes.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::sort(data.link_changes.begin(), data.link_changes.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  SKL_RETURN_IF_ERROR(d->doc_.RestoreHistory(std::move(data)));
  // Rows beyond a stack's depth (dropped steps not yet deleted) are stale.
  d->stacks_.MarkStale(d->doc_);
  std::map<std::string, SelectionData, std::less<>> selections;
  for (const auto& [user, blob] : loaded.selections) {
    SKL_ASSIGN_OR_RETURN(selections[user], ParseSelection(blob));
  }
  SKL_RETURN_IF_ERROR(d->doc_.RestoreSelections(selections));
  for (const auto& [cid, blob] : loaded.comments) SKL_RETURN_IF_ERROR(d->comments_.Load(cid, blob));
  for (const auto& [user, blob] : loaded.reviews) SKL_RETURN_IF_ERROR(d->reviews_.Load(user, blob));
  for (const auto& [user, role] : loaded.shares) d->shares_[user] = role;
  // The stored row may lag the revisions (see CommitRecord::write_row).
  d->row_.nodes = d->doc_.skeleton().NodeCount();
  d->row_dirty_ = true;
  if (!d->row_.mesh.empty()) {
    auto mesh = shared->load_mesh(d->row_.mesh);
    if (mesh.ok()) {
      d->mesh_ = *mesh;
    } else {
      Log(LogLevel::kWarning, "attached mesh unavailable",
          {{"document", id}, {"mesh", d->row_.mesh}, {"error", mesh.status().ToString()}});
    }
  }
  return d;
}

std::string DocumentState::owner() const {
  std::shared_lock lock(state_mu_);
  return row_.owner;
}

std::string DocumentState::RoleOf(const std::string& user) const {
  std::shared_lock lock(state_mu_);
  if (user == row_.owner) return "owner";
  auto it = shares_.find(user);
  return it == shares_.end() ? std::string() : it->second;
}

std::uint64_t DocumentState::revision() const {
  std::shared_lock lock(state_mu_);
  return doc_.revision();
}

void DocumentState::DescribeLocked(const std::string& user, v1::Document* out) const {
  out->set_id(id_);
  out->set_name(ShownText(row_.name));
  out->set_revision(doc_.revision());
  out->MergeFrom(CountsLocked());
  out->set_mesh(mesh_ ? mesh_->id : row_.mesh);
  out->set_owner(row_.owner);
  out->set_create_time_ms(row_.create_time_ms);
  out->set_update_time_ms(row_.update_time_ms);
  if (user == row_.owner) {
    out->set_role("owner");
    for (const auto& [u, role] : shares_) {
      v1::DocumentShare* share = out->add_shares();
      share->set_user(u);
      share->set_role(role);
    }
  } else if (auto it = shares_.find(user); it != shares_.end()) {
    out->set_role(it->second);
  }
}

const v1::Document& DocumentState::CountsLocked() const {
  std::lock_guard lock(counts_mu_);
  if (counts_revision_ != doc_.revision()) {
    counts_.Clear();
    FillCounts(doc_.skeleton(), &counts_);
    counts_revision_ = doc_.revision();
  }
  return counts_;
}

v1::Document DocumentState::Describe(const std::string& user) const {
  std::shared_lock lock(state_mu_);
  v1::Document d;
  DescribeLocked(user, &d);
  return d;
}

std::string DocumentState::SnapshotBlob() const {
  return server::SnapshotBlob(doc_.skeleton(), doc_.ExportChangeRecords());
}

void DocumentState::SetHistoryBudget(std::size_t bytes) {
  std::lock_guard seq(command_mu_);
  std::unique_lock lock(state_mu_);
  doc_.SetMaxHistoryBytes(bytes);
}

Status DocumentState::EnsureTopStepLoaded(const std::string& user, int stack) {
  if (!doc_.TopStepEvicted(user, stack)) return Status::Ok();
  std::optional<std::uint64_t> seq = stacks_.TopSeq(user, stack);
  if (!seq)
    return Status(StatusCode::kDataLoss, "the stored undo stack of " + user + " is missing a step");
  SKL_ASSIGN_OR_RETURN(std::string blob, shared_->store->LoadStep(id_, user, stack, *seq));
  SKL_ASSIGN_OR_RETURN(HistoryStep step, ParseStep(blob));
  std::unique_lock lock(state_mu_);
  return doc_.ReloadTopStep(user, stack, std::move(step.edit));
}

Status DocumentState::Persist(PreparedCommit prepared, CommitDelta delta, const std::string& op,
                              const std::string& kind, const std::string& request_id,
                              const std::string& response,
                              const std::function<Status()>& stop,
                              std::optional<std::uint64_t> of_revision) {
  // Everything here reads doc_ without state_mu_: this is the only writer
  // (command_mu_), and readers only read.
  const std::string user = prepared.user;
  const Edit& edit = prepared.edit;
  CommitRecord rec;
  rec.document = id_;
  std::int64_t now = NowMs();
  rec.revision.revision = prepared.revision;
  rec.nodes = doc_.skeleton().NodeCount() + edit.added_nodes.size() - edit.removed_nodes.size();
  // The delta was converted once (CommitDelta): the stored revision and a
  // pushed stack step hold its bytes, the change event the message.
  rec.revision.delta = std::move(delta.blob);
  // The stack rows change on a copy, adopted once the commit is durable.
  UndoStackMirror::Pending stacks =
      stacks_.Mirror(prepared, rec.revision.delta, &rec.stack_changes);
  rec.revision.author = user;
  rec.revision.time_ms = now;
  rec.revision.op = op;
  rec.revision.kind = kind;
  rec.revision.summary = Summary(edit);
  rec.revision.of_revision = of_revision;
  auto event = std::make_shared<v1::WatchEvent>();
  v1::Change* change = event->mutable_change();
  change->set_revision(prepared.revision);
  change->set_author(user);
  change->set_time_ms(now);
  change->set_op(op);
  *change->mutable_delta() = std::move(delta.message);
  rec.update_time_ms = now;
  if (!request_id.empty()) {
    rec.request_user = user;
    rec.request_id = request_id;
    rec.request_response = response;
  }
  std::uint64_t bytes_since_snapshot = bytes_since_snapshot_ + rec.revision.delta.size();
  if (bytes_since_snapshot > std::max<std::uint64_t>(shared_->snapshot_bytes,
                                                    64 * doc_.skeleton().NodeCount())) {
    // The state this commit starts from: memory holds no later one yet.
    rec.snapshot = SnapshotBlob();
    rec.snapshot_revision = prepared.base_revision;
    bytes_since_snapshot = rec.revision.delta.size();
  }
  // A shared store's other instances list the document from its row: every
  // commit writes it there.
  rec.write_row = rec.snapshot.has_value() || shared_->store->shared();
  // Review marks of the nodes this changes go stale, in the same transaction.
  // (reviews_ changes only under command_mu_, which this holds.)
  std::map<std::string, UserMarks> staled = reviews_.Staled(edit, prepared.revision, user);
  for (const auto& [reviewer, marks] : staled)
    rec.annotations.push_back({.kind = AnnotationRow::Kind::kReview,
                               .key = reviewer,
                               .state = DocumentReviews::Blob(marks),
                               .revision = prepared.revision,
                               .time_ms = now,
                               .user = user});
  // The last moment a call may still be stopped: after this, it commits.
  if (stop) SKL_RETURN_IF_ERROR(stop());
  rec.lease_epoch = lease_epoch_;
  Status st = shared_->store->Commit(rec);
  if (!st.ok() && st.reason() == "LEASE_LOST") {
    Log(LogLevel::kWarning, "commit fenced: the lease passed to another instance",
        {{"document", id_}});
    return Status::Unavailable("document " + id_ +
                               " moved to another server instance; nothing was committed")
        .WithReason("LEASE_LOST");
  }
  if (!st.ok()) {
    Log(LogLevel::kError, "commit not durable", {{"document", id_}, {"error", st.ToString()}});
    return Status::Unavailable("the edit could not be stored (" + st.message() +
                               "); it was not acknowledged and nothing changed")
        .WithReason("NOT_STORED");
  }
  // Durable: now memory follows.
  stacks_.Adopt(std::move(stacks));
  bytes_since_snapshot_ = bytes_since_snapshot;
  // Comments anchored to a node follow it, and keep its last position when it goes.
  // (comments_ changes only under command_mu_, which this holds.)
  std::vector<DocumentComments::Anchoring> moved_comments = comments_.Moved(edit);
  std::vector<AnnotationRow> comment_rows;
  std::vector<v1::Comment> anchored;  // comments the edit moved, orphaned or anchored again
  {
    std::unique_lock lock(state_mu_);
    // Branch comments follow their branch (found before the skeleton moves on).
    std::vector<DocumentComments::BranchFollow> branch_comments =
        comments_.BranchesTouched(edit, doc_.skeleton());
    doc_.Execute(std::move(prepared));
    row_.revision = rec.revision.revision;
    row_.update_time_ms = now;
    row_.nodes = rec.nodes;
    // A row written without the counts (not known before the commit) still
    // needs FlushRow.
    row_dirty_ = !rec.write_row || !rec.counts;
    recent_.push_back(event);
    recent_bytes_ += rec.revision.delta.size();
    // Bounded in count and in bytes; a resuming watcher older than what is
    // kept gets a snapshot instead.
    // (A single change larger than the byte budget is not kept at all.)
    while (!recent_.empty() &&
           (recent_.size() > shared_->retained_changes ||
            recent_bytes_ > shared_->retained_change_bytes)) {
      recent_bytes_ -= std::min<std::uint64_t>(recent_bytes_,
                                               recent_.front()->change().delta().ByteSizeLong());
      recent_.pop_front();
    }
    if (!request_id.empty()) RememberRequestLocked(user, request_id, response);
    auto journal = [&](std::vector<std::pair<std::string, std::string>> rows) {
      for (auto& [cid, blob] : rows) {
        if (auto it = comments_.all().find(cid); it != comments_.all().end())
          anchored.push_back(it->second);
        comment_rows.push_back({.kind = AnnotationRow::Kind::kComment,
                                .key = std::move(cid),
                                .state = std::move(blob),
                                .revision = rec.revision.revision,
                                .time_ms = now,
                                .user = user});
      }
    };
    journal(comments_.Move(moved_comments));
    journal(comments_.Follow(branch_comments, doc_.skeleton()));
    reviews_.Adopt(std::move(staled));
  }
  // After the commit (a comment that follows its node is not worth refusing
  // the edit for): a failure leaves the stored comment at its old place, and
  // is logged.
  if (Status st = shared_->store->PutAnnotations(id_, comment_rows, lease_epoch_); !st.ok())
    Log(LogLevel::kError, "comment anchors not stored", {{"document", id_}, {"error", st.ToString()}});
  hub_.Publish(event);
  // Watchers see the comments the edit moved, orphaned or anchored again.
  for (const v1::Comment& c : anchored) PublishComment(v1::CommentEvent::EDITED, c, user);
  return Status::Ok();
}

void DocumentState::RememberRequestLocked(const std::string& user, const std::string& request_id,
                                          const std::string& response) {
  recent_requests_[{user, request_id}] = response;
  request_order_.emplace_back(user, request_id);
  while (request_order_.size() > 1000) {
    recent_requests_.erase(request_order_.front());
    request_order_.pop_front();
  }
}

StatusOr<v1::ApplyCommandsResponse> DocumentState::ApplyCommands(
    const std::string& user, const v1::ApplyCommandsRequest& request, const LongCall* call) {
  std::lock_guard seq(command_mu_);
  const std::string& rid = request.request_id();
  if (!rid.empty()) {
    std::string stored;
    {
      std::shared_lock lock(state_mu_);
      auto it = recent_requests_.find({user, rid});
      if (it != recent_requests_.end()) stored = it->second;
    }
    if (stored.empty()) {
      SKL_ASSIGN_OR_RETURN(auto found, shared_->store->FindRequest(id_, user, rid));
      if (found) stored = *found;
    }
    if (!stored.empty()) {
      v1::ApplyCommandsResponse r;
      if (r.ParseFromString(stored)) return r;
    }
  }
  if (request.commands_size() == 0)
    return Status::InvalidArgument("the batch has no commands").WithReason("EMPTY_BATCH");
  if (static_cast<std::size_t>(request.commands_size()) > shared_->max_batch)
    return Status::ResourceExhausted("the batch has " + std::to_string(request.commands_size()) +
                                     " commands; the limit is " +
                                     std::to_string(shared_->max_batch))
        .WithReason("BATCH_TOO_LARGE");
  if (request.has_expected_revision())
    SKL_RETURN_IF_ERROR(doc_.CheckRevision(request.expected_revision()));
  CommandEnv env;
  env.surface = mesh_ ? mesh_->surface.get() : nullptr;
  // Only a paste reads the clipboard, and a clipboard not in memory costs a
  // store read: other batches never look.
  if (std::any_of(request.commands().begin(), request.commands().end(),
                  [](const v1::Command& c) { return c.op_case() == v1::Command::kPaste; }))
    env.clipboard = ClipboardOf(user);
  auto copied = std::make_shared<std::optional<ops::Clipboard>>();
  std::vector<BatchCommand> commands;
  std::vector<std::string> names;
  bool long_running = false;
  for (int i = 0; i < request.commands_size(); ++i) {
    StatusOr<BoundCommand> b = BindCommand(request.commands(i), env, copied);
    if (!b.ok())
      return CommandError(static_cast<std::size_t>(i),
                          static_cast<std::size_t>(request.commands_size()), b.status());
    names.push_back(b->op);
    long_running = long_running || b->long_running;
    commands.push_back(std::move(b->run));
  }
  // Every command computes under the call's interruption check (cancelled,
  // deadline, shutdown, CPU budget) and reports its progress.
  std::function<Status()> stop = StopCheck(call, "nothing was committed");
  if (call) {
    for (std::size_t i = 0; i < commands.size(); ++i) {
      BatchCommand inner = std::move(commands[i]);
      std::string stage = names[i];
      std::size_t n = commands.size();
      commands[i] = [inner = std::move(inner), stage, i, n, call, stop](const Skeleton& s) {
        const std::string of =
            n > 1 ? "command " + std::to_string(i + 1) + " of " + std::to_string(n) : "";
        auto send = [&](double within, const std::string& message) {
          v1::Progress p;
          p.set_stage(stage);
          p.set_fraction((static_cast<double>(i) + within) / static_cast<double>(n));
          p.set_message(of.empty() ? message
                                   : message.empty() ? of : of + ", " + message);
          call->progress(p);
        };
        std::optional<ProgressScope> progress;
        if (call->progress) {
          send(0, "");
          // What the operation reports as it goes (progress.h), passed on at
          // each hundredth of the way or every 200 ms, whichever is first.
          progress.emplace([&, last = 0.0, at = std::chrono::steady_clock::now()](
                               double f, const std::string& message) mutable {
            auto now = std::chrono::steady_clock::now();
            if (f - last < 0.01 && now - at < std::chrono::milliseconds(200)) return;
            last = f;
            at = now;
            send(std::clamp(f, 0.0, 1.0), message);
          });
        }
        if (!stop) return inner(s);
        InterruptScope scope(stop);
        scope.Check();
        return inner(s);
      };
    }
  }
  std::string op = JoinOps(names);
  // Whatever the outcome, a large computation's memory goes back afterwards
  // (validate_only and refusals keep nothing).
  struct Release {
    WorkPool* pool;
    bool large;
    ~Release() {
      if (large) ReleaseMemorySoon(pool);
    }
  };
  BatchCommit result;
  // Compute the batch's effect without changing the document. Readers go on
  // reading: one command reads the skeleton as it is; several run on a
  // working copy when any may take long, else tentatively on the document's
  // own skeleton under the exclusive lock (quick commands only).
  if (commands.size() == 1) {
    StatusOr<OpResult> r = RunCommand(commands[0], doc_.skeleton());
    if (!r.ok()) return r.status();
    result.edit = std::move(r->edit);
    result.reports.push_back(std::move(r->report));
  } else if (long_running) {
    Skeleton working = doc_.skeleton();
    SKL_ASSIGN_OR_RETURN(BatchResult b, RunBatch(&working, commands));
    result.edit = std::move(b.edit);
    result.reports = std::move(b.reports);
  } else {
    std::unique_lock lock(state_mu_);
    SKL_ASSIGN_OR_RETURN(result, doc_.CommitBatch(user, commands, op, request.merge_key(),
                                                  /*validate_only=*/true));
  }
  Release release{shared_->pool, EditSize(result.edit) >= kLargeEditNodes};
  if (stop) SKL_RETURN_IF_ERROR(stop());
  // The node limit, for every operation that may add nodes (checked on the
  // effect, so that it holds whatever the parameters).
  const std::size_t before = doc_.skeleton().NodeCount();
  const std::size_t after =
      before + result.edit.added_nodes.size() - result.edit.removed_nodes.size();
  if (after > shared_->max_nodes && after > before)
    return Status::ResourceExhausted("the batch would leave " + std::to_string(after) +
                                     " nodes; the limit is " + std::to_string(shared_->max_nodes))
        .WithReason("TOO_MANY_NODES");
  v1::ApplyCommandsResponse response;
  for (std::size_t i = 0; i < result.reports.size(); ++i)
    ToProto(result.reports[i], names[i], response.add_reports());
  if (request.validate_only()) {
    // The reply is all; nothing of the computation is kept.
    if (Status st = CheckApplicable(doc_.skeleton(), result.edit); !st.ok()) return st;
    ToProto(result.edit, response.mutable_delta());
    response.set_revision(doc_.revision());
    response.set_committed(false);
    if (!result.edit.empty()) response.set_would_be_revision(doc_.revision() + 1);
    return response;
  }
  if (result.edit.empty()) {
    // Nothing to change (a copy; nothing outside the mesh): no revision and
    // no undo step; the reply carries the reports and the current revision.
    response.set_revision(doc_.revision());
    response.set_committed(false);
    if (copied->has_value()) SKL_RETURN_IF_ERROR(KeepClipboard(user, **copied));
    // A retry gets this answer, not a new computation against a document
    // that may have changed since (kept in memory: no revision holds it).
    if (!rid.empty()) {
      std::unique_lock lock(state_mu_);
      RememberRequestLocked(user, rid, response.SerializeAsString());
    }
    return response;
  }
  StatusOr<PreparedCommit> prepared =
      doc_.PrepareCommit(user, std::move(result.edit), op, request.merge_key());
  if (!prepared.ok()) return prepared.status();
  CommitDelta delta(prepared->edit);
  *response.mutable_delta() = delta.message;
  response.set_revision(prepared->revision);
  response.set_committed(true);
  SKL_RETURN_IF_ERROR(Persist(std::move(prepared).value(), std::move(delta), op, "edit", rid,
                              rid.empty() ? std::string() : response.SerializeAsString(), stop));
  if (copied->has_value()) SKL_RETURN_IF_ERROR(KeepClipboard(user, **copied));
  return response;
}

Status DocumentState::KeepClipboard(const std::string& user, const ops::Clipboard& clip) {
  store_pb::StoredClipboard stored;
  for (const Node& n : clip.nodes) ToProto(n, stored.add_nodes());
  for (const Link& l : clip.links) ToProto(l, stored.add_links());
  stored.set_source(Value(clip.source));
  SKL_RETURN_IF_ERROR(shared_->store->PutClipboard(user, stored.SerializeAsString()));
  shared_->clipboards->Put(user, clip);
  return Status::Ok();
}

std::shared_ptr<const ops::Clipboard> DocumentState::ClipboardOf(const std::string& user) {
  // On a shared store the user may have copied through another instance
  // since: the stored clipboard is the truth.
  if (!shared_->store->shared())
    if (auto c = shared_->clipboards->Get(user)) return c;
  // Not in memory since the server started: the stored one, if any.
  StatusOr<std::optional<std::string>> blob = shared_->store->GetClipboard(user);
  if (!blob.ok() || !blob->has_value()) return nullptr;
  store_pb::StoredClipboard stored;
  if (!stored.ParseFromString(**blob)) return nullptr;
  ops::Clipboard clip;
  for (const v1::Node& n : stored.nodes()) clip.nodes.push_back(FromProto(n));
  for (const v1::Link& l : stored.links()) {
    StatusOr<Link> link = FromProto(l);
    if (!link.ok()) return nullptr;
    clip.links.push_back(*link);
  }
  clip.source = NodeId{stored.source()};
  if (!ops::ValidateClipboard(clip).ok()) return nullptr;
  shared_->clipboards->Put(user, clip);
  return shared_->clipboards->Get(user);
}

StatusOr<v1::UndoResponse> DocumentState::UndoRedo(const std::string& user, bool undo,
                                                   std::optional<std::uint64_t> expected,
                                                   std::vector<v1::NodeConflict>* conflicts,
                                                   const LongCall* call) {
  std::lock_guard seq(command_mu_);
  if (expected) SKL_RETURN_IF_ERROR(doc_.CheckRevision(*expected));
  SKL_RETURN_IF_ERROR(EnsureTopStepLoaded(user, undo ? 0 : 1));
  StatusOr<PreparedCommit> p = undo ? doc_.PrepareUndo(user) : doc_.PrepareRedo(user);
  if (!p.ok()) {
    if (conflicts) {
      for (const Conflict& k : undo ? doc_.UndoConflicts(user) : doc_.RedoConflicts(user)) {
        for (NodeId n : k.nodes) {
          v1::NodeConflict nc;
          nc.set_node(Value(n));
          if (k.last_change) {
            nc.set_user(k.last_change->user);
            nc.set_revision(k.last_change->revision);
          }
          conflicts->push_back(nc);
        }
      }
    }
    return std::move(p).status();
  }
  CommitDelta delta(p->edit);
  v1::UndoResponse r;
  r.set_revision(p->revision);
  *r.mutable_delta() = delta.message;
  r.set_step_revision(p->step_revision);
  r.set_op(p->op);
  const std::uint64_t step_revision = p->step_revision;
  SKL_RETURN_IF_ERROR(Persist(std::move(p).value(), std::move(delta), undo ? "undo" : "redo",
                              undo ? "undo" : "redo", {}, {},
                              StopCheck(call, "nothing was committed"), step_revision));
  return r;
}

StatusOr<Skeleton> DocumentState::SkeletonAt(std::optional<std::uint64_t> at) const {
  SKL_ASSIGN_OR_RETURN(std::optional<std::uint64_t> past, PastRevision(at));
  if (!past) {
    std::shared_lock lock(state_mu_);
    return doc_.skeleton();
  }
  const std::uint64_t revision = *past;
  SKL_ASSIGN_OR_RETURN(auto snap, shared_->store->SnapshotAtOrBefore(id_, revision));
  SKL_ASSIGN_OR_RETURN(Skeleton s, ParseSnapshotSkeleton(snap.second));
  SKL_ASSIGN_OR_RETURN(auto revs, shared_->store->Revisions(id_, snap.first + 1, revision));
  for (const RevisionRow& r : revs) {
    SKL_ASSIGN_OR_RETURN(Edit e, ParseDelta(r.delta));
    Status st = Apply(e, &s);
    if (!st.ok()) return Status(StatusCode::kDataLoss, "revision " + std::to_string(r.revision) + " does not apply");
  }
  return s;
}

StatusOr<v1::RestoreRevisionResponse> DocumentState::Restore(const std::string& user,
                                                             std::uint64_t revision,
                                                             const LongCall* call) {
  std::lock_guard seq(command_mu_);
  Skeleton target;
  {
    std::uint64_t current = doc_.revision();
    if (revision > current)
      return Status::NotFound("document " + id_ + " has no revision " + std::to_string(revision));
    if (revision == current) {
      target = doc_.skeleton();
    } else {
      SKL_ASSIGN_OR_RETURN(auto snap, shared_->store->SnapshotAtOrBefore(id_, revision));
      SKL_ASSIGN_OR_RETURN(target, ParseSnapshotSkeleton(snap.second));
      SKL_ASSIGN_OR_RETURN(auto revs, shared_->store->Revisions(id_, snap.first + 1, revision));
      for (const RevisionRow& r : revs) {
        SKL_ASSIGN_OR_RETURN(Edit e, ParseDelta(r.delta));
        SKL_RETURN_IF_ERROR(Apply(e, &target));
      }
    }
  }
  Edit edit = Diff(doc_.skeleton(), target);
  edit.next_id = NodeId{0};  // ids never go back; the current next id stays
  if (edit.empty()) {
    // The document already holds that skeleton: like any empty result, this
    // commits nothing (the reply's revision is the current one).
    v1::RestoreRevisionResponse r;
    r.set_revision(doc_.revision());
    return r;
  }
  SKL_ASSIGN_OR_RETURN(PreparedCommit p, doc_.PrepareCommit(user, std::move(edit), "restore"));
  CommitDelta delta(p.edit);
  v1::RestoreRevisionResponse r;
  r.set_revision(p.revision);
  *r.mutable_delta() = delta.message;
  SKL_RETURN_IF_ERROR(Persist(std::move(p), std::move(delta), "restore", "restore", {}, {},
                              StopCheck(call, "nothing was committed"), revision));
  return r;
}

Status DocumentState::Rename(const std::string& name) {
  std::lock_guard seq(command_mu_);
  std::int64_t now = NowMs();
  SKL_RETURN_IF_ERROR(shared_->store->RenameDocument(id_, name, now, lease_epoch_));
  std::unique_lock lock(state_mu_);
  row_.name = name;
  row_.update_time_ms = now;
  return Status::Ok();
}

StatusOr<v1::Mesh> DocumentState::AttachMesh(const std::string& mesh_id) {
  std::lock_guard seq(command_mu_);
  std::shared_ptr<const LiveMesh> mesh;
  if (!mesh_id.empty()) {
    SKL_ASSIGN_OR_RETURN(mesh, shared_->load_mesh(mesh_id));
  }
  SKL_RETURN_IF_ERROR(shared_->store->SetDocumentMesh(id_, mesh_id, lease_epoch_));
  std::unique_lock lock(state_mu_);
  mesh_ = mesh;
  row_.mesh = mesh_id;
  return mesh ? mesh->info : v1::Mesh();
}

Status DocumentState::Share(const std::string& user, const std::string& role) {
  std::lock_guard seq(command_mu_);
  SKL_RETURN_IF_ERROR(shared_->store->PutShare(id_, user, role, lease_epoch_));
  {
    std::unique_lock lock(state_mu_);
    if (role.empty()) {
      shares_.erase(user);
    } else {
      shares_[user] = role;
    }
  }
  if (role.empty()) {
    // A revoked user sees nothing more: their streams end, and the others'
    // presence lists drop them.
    hub_.CloseUser(user);
    PublishPresence();
  }
  return Status::Ok();
}

std::vector<std::pair<std::string, std::string>> DocumentState::Shares() const {
  std::shared_lock lock(state_mu_);
  return {shares_.begin(), shares_.end()};
}

void DocumentState::CloseWatchers() { hub_.CloseAll(); }

void DocumentState::HandOver() {
  handed_over_ = true;
  hub_.CloseAll();
}

std::shared_ptr<const LiveMesh> DocumentState::mesh() const {
  std::shared_lock lock(state_mu_);
  return mesh_;
}

StatusOr<v1::GetDocumentResponse> DocumentState::Get(std::optional<std::uint64_t> revision,
                                                     bool with_skeleton,
                                                     const std::string& user) const {
  v1::GetDocumentResponse r;
  {
    std::shared_lock lock(state_mu_);
    if (!revision || *revision == doc_.revision()) {
      DescribeLocked(user, r.mutable_document());
      r.set_revision(doc_.revision());
      if (with_skeleton) ToProto(doc_.skeleton(), r.mutable_skeleton());
      return r;
    }
    DescribeLocked(user, r.mutable_document());
  }
  SKL_ASSIGN_OR_RETURN(Skeleton s, SkeletonAt(revision));
  r.set_revision(*revision);
  r.mutable_document()->set_revision(*revision);
  FillCounts(s, r.mutable_document());
  if (with_skeleton) ToProto(s, r.mutable_skeleton());
  return r;
}

Status DocumentState::FlushRowIfIdle(std::int64_t idle_ms) {
  std::unique_lock seq(command_mu_, std::try_to_lock);
  if (!seq.owns_lock()) return Status::Ok();
  {
    std::shared_lock lock(state_mu_);
    if (!row_dirty_ || NowMs() - row_.update_time_ms < idle_ms) return Status::Ok();
  }
  seq.unlock();
  return FlushRow();
}

Status DocumentState::FlushRow() {
  std::lock_guard seq(command_mu_);
  DocumentRow row;
  {
    std::shared_lock lock(state_mu_);
    if (!row_dirty_) return Status::Ok();
    row = row_;
    row.counts = CountsFromProto(CountsLocked());
  }
  SKL_RETURN_IF_ERROR(shared_->store->UpdateDocumentRow(id_, row.revision, row.update_time_ms,
                                                        row.nodes, row.counts, lease_epoch_));
  std::unique_lock lock(state_mu_);
  row_dirty_ = false;
  return Status::Ok();
}

}  // namespace skeletonlab::server

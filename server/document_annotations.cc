// DocumentState's comments and the annotation journal: adding, editing and
// deleting comments, reading comments as they were at an old revision, and
// the history listing with annotations beside the revisions
// (docs/architecture.md, "Annotations and the journal").
#include <algorithm>
#include <cstdlib>
#include <tuple>

#include "convert/convert.h"
#include "document_state.h"

namespace skeletonlab::server {
namespace {

// The first line of a comment's text, cut at `limit` bytes on a character
// boundary, with an ellipsis when cut.
std::string Excerpt(const std::string& text, std::size_t limit = 60) {
  std::string line = text.substr(0, text.find('\n'));
  bool cut = line.size() < text.size();
  if (line.size() > limit) {
    std::size_t end = limit;
    while (end > 0 && (static_cast<unsigned char>(line[end]) & 0xC0) == 0x80) --end;
    line.resize(end);
    cut = true;
  }
  return cut ? line + "\u2026" : line;
}

// "c3 on node 5: "text"", "c7, reply to c3: "text"".
std::string CommentSummary(const v1::Comment& c) {
  std::string where;
  if (!c.reply_to().empty())
    where = ", reply to " + c.reply_to();
  else if (c.has_node())
    where = " on node " + std::to_string(c.node());
  else if (c.has_branch())
    where = " on branch " + std::to_string(c.branch().a()) + "-" + std::to_string(c.branch().b());
  else
    where = " on the document";
  return c.id() + where + ": \"" + Excerpt(c.text()) + "\"";
}

AnnotationRow CommentChange(const v1::Comment& c, bool deleted, const std::string& user,
                            std::string op, std::int64_t now) {
  return {.kind = AnnotationRow::Kind::kComment,
          .key = c.id(),
          .state = deleted ? std::string() : DocumentComments::Blob(c),
          .revision = c.revision(),
          .time_ms = now,
          .user = user,
          .op = std::move(op),
          .summary = CommentSummary(c)};
}

// A position in the history listing, newest first: (revision, 0) is the
// revision's own entry, (revision, seq) an annotation made while it was
// current (after the revision's entry in time, so before it in the listing).
// `all`: every entry of the revision, its annotations included.
struct LogPosition {
  std::uint64_t revision = 0;
  std::uint64_t seq = 0;
  bool all = true;
};

// Page tokens: "R" (every entry of revision R and below) or "R:S" (the entry
// at key (R, S) and below).
StatusOr<LogPosition> ParseLogToken(const std::string& token) {
  LogPosition p;
  char* end = nullptr;
  p.revision = std::strtoull(token.c_str(), &end, 10);
  if (end != token.c_str() && end != nullptr && *end == ':') {
    const char* seq = end + 1;
    p.seq = std::strtoull(seq, &end, 10);
    p.all = false;
    if (end == seq) end = nullptr;
  }
  if (end == nullptr || end == token.c_str() || *end != '\0')
    return Status::InvalidArgument("bad page token").WithReason("BAD_PAGE_TOKEN");
  return p;
}

void FillRevision(const RevisionRow& row, bool with_delta, v1::Revision* r) {
  r->set_revision(row.revision);
  r->set_author(row.author);
  r->set_time_ms(row.time_ms);
  r->set_op(row.op);
  r->set_kind(row.kind);
  r->set_summary(row.summary);
  if (row.of_revision) r->set_of_revision(*row.of_revision);
  if (with_delta) r->mutable_delta()->ParseFromString(row.delta);
}

void FillAnnotation(const AnnotationRow& a, v1::Revision* r) {
  r->set_revision(a.revision);
  r->set_author(a.user);
  r->set_time_ms(a.time_ms);
  r->set_op(a.op);
  r->set_summary(a.summary);
  if (a.kind == AnnotationRow::Kind::kComment) {
    r->set_kind("comment");
    r->set_comment(a.key);
  } else {
    r->set_kind("review");
    r->set_nodes(a.nodes);
  }
}

}  // namespace

StatusOr<v1::Comment> DocumentState::AddComment(const std::string& user,
                                                const v1::AddCommentRequest& r) {
  SKL_RETURN_IF_ERROR(DocumentComments::CheckNew(r));
  v1::Comment c;
  {
    std::lock_guard seq(command_mu_);
    {
      std::unique_lock lock(state_mu_);
      SKL_ASSIGN_OR_RETURN(c, comments_.Add(user, r, doc_.skeleton(), doc_.revision(), NowMs()));
    }
    SKL_RETURN_IF_ERROR(shared_->store->PutAnnotations(
        id_, {CommentChange(c, false, user, c.reply_to().empty() ? "comment" : "reply",
                            c.update_time_ms())}, lease_epoch_));
  }
  PublishComment(v1::CommentEvent::ADDED, c, user);
  return c;
}

StatusOr<v1::Comment> DocumentState::EditComment(const std::string& user,
                                                 const std::string& comment,
                                                 std::optional<std::string> text,
                                                 std::optional<bool> resolved) {
  v1::Comment c;
  v1::CommentEvent::Kind kind = v1::CommentEvent::EDITED;
  {
    std::lock_guard seq(command_mu_);
    {
      std::unique_lock lock(state_mu_);
      SKL_ASSIGN_OR_RETURN(
          c, comments_.Update(user, comment, text, resolved, doc_.revision(), NowMs(), &kind));
    }
    const char* op = kind == v1::CommentEvent::RESOLVED   ? "resolve"
                     : kind == v1::CommentEvent::REOPENED ? "reopen"
                                                          : "edit-comment";
    SKL_RETURN_IF_ERROR(
        shared_->store->PutAnnotations(id_, {CommentChange(c, false, user, op, c.update_time_ms())}, lease_epoch_));
  }
  PublishComment(kind, c, user);
  return c;
}

Status DocumentState::DeleteComment(const std::string& user, const std::string& comment) {
  v1::Comment c;
  {
    std::lock_guard seq(command_mu_);
    std::uint64_t revision;
    {
      std::unique_lock lock(state_mu_);
      SKL_ASSIGN_OR_RETURN(c, comments_.Delete(user, comment, row_.owner));
      revision = doc_.revision();
    }
    v1::Comment gone = c;
    gone.set_revision(revision);
    SKL_RETURN_IF_ERROR(shared_->store->PutAnnotations(
        id_, {CommentChange(gone, true, user, "delete-comment", NowMs())}, lease_epoch_));
  }
  PublishComment(v1::CommentEvent::DELETED, c, user);
  return Status::Ok();
}

std::vector<v1::Comment> DocumentState::Comments(bool include_resolved) const {
  std::shared_lock lock(state_mu_);
  return comments_.List(include_resolved);
}

StatusOr<std::optional<std::uint64_t>> DocumentState::PastRevision(
    std::optional<std::uint64_t> revision) const {
  std::shared_lock lock(state_mu_);
  const std::uint64_t current = doc_.revision();
  if (!revision || *revision == current) return std::optional<std::uint64_t>();
  if (*revision > current)
    return Status::NotFound("document " + id_ + " has no revision " + std::to_string(*revision) +
                            " (it is at " + std::to_string(current) + ")")
        .WithReason("UNKNOWN_REVISION");
  return revision;
}

StatusOr<std::vector<v1::Comment>> DocumentState::CommentsAt(std::optional<std::uint64_t> revision,
                                                             bool include_resolved) const {
  SKL_ASSIGN_OR_RETURN(std::optional<std::uint64_t> past, PastRevision(revision));
  if (!past) return Comments(include_resolved);
  SKL_ASSIGN_OR_RETURN(auto rows,
                       shared_->store->AnnotationsAt(id_, AnnotationRow::Kind::kComment, *past));
  DocumentComments then;
  for (const AnnotationRow& a : rows) SKL_RETURN_IF_ERROR(then.Load(a.key, a.state));
  return then.List(include_resolved);
}

StatusOr<v1::ListRevisionsResponse> DocumentState::ListRevisions(
    const v1::ListRevisionsRequest& req) const {
  LogPosition pos{revision(), 0, true};
  if (!req.page_token().empty()) {
    SKL_ASSIGN_OR_RETURN(pos, ParseLogToken(req.page_token()));
  }
  const std::uint32_t size =
      req.page_size() == 0 ? 50 : std::min<std::uint32_t>(req.page_size(), 1000);
  const std::uint64_t top = pos.revision;
  const std::uint64_t from = top + 1 > size ? top + 1 - size : 0;
  SKL_ASSIGN_OR_RETURN(auto rows, shared_->store->Revisions(id_, from, top));
  v1::ListRevisionsResponse out;
  if (!req.include_annotations()) {
    for (auto it = rows.rbegin(); it != rows.rend(); ++it)
      FillRevision(*it, req.include_deltas(), out.add_revisions());
    if (from > 0) out.set_next_page_token(std::to_string(from - 1));
    return out;
  }
  // The annotations at or below the position: (R, 0) is the revision's own
  // entry, so its annotations are those of the revision before.
  std::vector<AnnotationRow> notes;
  if (pos.all || pos.seq > 0) {
    SKL_ASSIGN_OR_RETURN(notes, shared_->store->ListedAnnotations(id_, top, pos.all ? 0 : pos.seq, size));
  } else if (top > 0) {
    SKL_ASSIGN_OR_RETURN(notes, shared_->store->ListedAnnotations(id_, top - 1, 0, size));
  }
  // Merge, newest first, keeping only what both lists hold completely: the
  // revisions down to `from`, the annotations down to the last one read when
  // the store had more.
  using Key = std::pair<std::uint64_t, std::uint64_t>;
  Key bound{from, 0};
  if (notes.size() == size) bound = std::max(bound, Key{notes.back().revision, notes.back().seq});
  auto rit = rows.rbegin();
  auto nit = notes.begin();
  std::size_t listed = 0;
  std::optional<Key> next;
  while (true) {
    const bool have_r = rit != rows.rend() && Key{rit->revision, 0} >= bound;
    const bool have_n = nit != notes.end() && Key{nit->revision, nit->seq} >= bound;
    if (!have_r && !have_n) break;
    const bool take_note = have_n && (!have_r || Key{nit->revision, nit->seq} > Key{rit->revision, 0});
    const Key key = take_note ? Key{nit->revision, nit->seq} : Key{rit->revision, 0};
    if (listed == size) {
      next = key;
      break;
    }
    if (take_note) {
      FillAnnotation(*nit++, out.add_revisions());
    } else {
      FillRevision(*rit++, req.include_deltas(), out.add_revisions());
    }
    ++listed;
  }
  if (next) {
    out.set_next_page_token(std::to_string(next->first) + ":" + std::to_string(next->second));
  } else if (bound.second > 0) {
    // Stopped below an annotation: what follows is at (R, seq - 1) and below.
    out.set_next_page_token(std::to_string(bound.first) + ":" + std::to_string(bound.second - 1));
  } else if (bound.first > 0) {
    out.set_next_page_token(std::to_string(bound.first - 1));
  }
  return out;
}

}  // namespace skeletonlab::server

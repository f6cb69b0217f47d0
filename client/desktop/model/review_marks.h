// The review marks of the open document as the desktop shows them
// (docs/architecture.md, "Reviewing as a team"): every user's freshly marked
// nodes, the stale marks (who changed them, at which revision) and the
// coverage, read from the server (CollaborationService.GetReviewStatus with
// include_marks). The desktop keeps no review state of its own: this is the
// last answer, read again when it may have changed.
//
//   ReviewTracker* t = model->review();
//   t->SetActive(true);            // review mode or "show review marks" on
//   t->marks().fresh.at("alice");  // her fresh marks, sorted
//   t->CoverageText("alice");      // "reviewed: you 80%, team 90%, 3 stale"
//
// When it reads again: on a snapshot (document opened or resynchronized),
// after every applied revision (an edit makes marks stale), after the caller
// marks or clears, and when the change feed says another user marked or
// cleared (a review event); throttled, at most one read in flight and one
// after it. Inactive, it only notes that it is out of date and reads when
// activated.
//
// Thread-safety: interface thread only.
#pragma once

#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "client/desktop/model/session.h"

namespace skeletonlab::desktop {

class DocumentModel;

// One answer of GetReviewStatus, in plain types.
struct ReviewMarks {
  struct Coverage {
    std::string user;
    std::uint64_t fresh = 0;
    double coverage = 0;  // fresh / nodes
    std::uint64_t stale = 0;
  };
  struct Stale {
    std::string user;
    std::vector<std::uint64_t> nodes;
    std::string changed_by;
    std::uint64_t revision = 0;
  };
  bool known = false;  // an answer has arrived for the open document
  std::string document;
  std::uint64_t revision = 0;
  std::uint64_t nodes = 0;
  std::uint64_t any_fresh = 0;
  double any = 0;
  std::vector<Coverage> users;  // by name
  std::vector<Stale> stale;
  // Fresh marks per user, sorted ids (with include_marks).
  std::map<std::string, std::vector<std::uint64_t>> fresh;

  static ReviewMarks From(const v1::ReviewStatus& status);
  // The user's row (nullptr when the user has no marks).
  const Coverage* CoverageOf(const std::string& user) const;
  // Distinct node ids with a stale mark of anyone (gone nodes included).
  std::vector<std::uint64_t> StaleNodes() const;
};

// "80%", "<1%", "99%" (never 100% before every node is covered, nor 0% after
// the first one).
QString ReviewPercent(std::uint64_t fresh, std::uint64_t nodes);

class ReviewTracker : public QObject {
  Q_OBJECT
 public:
  ReviewTracker(Session* session, DocumentModel* model);

  const ReviewMarks& marks() const { return marks_; }
  // Reads again now (or as soon as the read in flight answers).
  void Refresh();
  // Reading after edits and review events; off: reads are postponed until on.
  void SetActive(bool active);
  bool active() const { return active_; }
  // Takes the counts of a MarkReviewed / ClearReview answer at once (it has
  // no marks), then reads the marks again.
  void Adopt(const v1::ReviewStatus& status);
  // "reviewed: you 80%, team 90%, 3 stale" (`me`: the caller's name); empty
  // before the first answer.
  QString CoverageText(const QString& me) const;
  // Per user: "alice: 47 nodes (23.6%), 45 stale", and the stale groups.
  QString Details() const;

  // Forgets the marks (the document was closed).
  void Clear();

  // Reads answered (for tests).
  int reads() const { return reads_; }
  bool busy() const { return in_flight_ || pending_; }

  // The least time between two reads, in milliseconds.
  static constexpr int kThrottleMs = 250;

 signals:
  void changed();

 private:
  void Read();
  void OnReset();

  Session* session_;
  DocumentModel* model_;
  ReviewMarks marks_;
  bool active_ = false;
  bool stale_ = true;       // something changed since the last full read
  bool in_flight_ = false;  // a full read
  bool pending_ = false;    // another full read wanted after it
  QTimer throttle_;
  int reads_ = 0;
};

}  // namespace skeletonlab::desktop

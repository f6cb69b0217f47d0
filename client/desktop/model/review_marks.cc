#include "client/desktop/model/review_marks.h"

#include <QStringList>
#include <algorithm>
#include <cmath>
#include <set>

#include "client/desktop/model/document_model.h"
#include "client/desktop/model/error_text.h"

namespace skeletonlab::desktop {

ReviewMarks ReviewMarks::From(const v1::ReviewStatus& s) {
  ReviewMarks m;
  m.known = true;
  m.document = s.document();
  m.revision = s.revision();
  m.nodes = s.nodes();
  m.any_fresh = s.any_fresh();
  m.any = s.any();
  for (const v1::ReviewCoverage& c : s.users())
    m.users.push_back({c.user(), c.fresh(), c.coverage(), c.stale()});
  for (const v1::StaleReviews& g : s.stale())
    m.stale.push_back({g.user(), std::vector<std::uint64_t>(g.nodes().begin(), g.nodes().end()),
                       g.changed_by(), g.revision()});
  for (const v1::UserReviewMarks& u : s.marks()) {
    std::vector<std::uint64_t>& nodes = m.fresh[u.user()];
    nodes.assign(u.nodes().begin(), u.nodes().end());
    std::sort(nodes.begin(), nodes.end());
  }
  return m;
}

const ReviewMarks::Coverage* ReviewMarks::CoverageOf(const std::string& user) const {
  for (const Coverage& c : users)
    if (c.user == user) return &c;
  return nullptr;
}

std::vector<std::uint64_t> ReviewMarks::StaleNodes() const {
  std::vector<std::uint64_t> out;
  for (const Stale& g : stale) out.insert(out.end(), g.nodes.begin(), g.nodes.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

QString ReviewPercent(std::uint64_t fresh, std::uint64_t nodes) {
  if (nodes == 0 || fresh == 0) return QStringLiteral("0%");
  if (fresh >= nodes) return QStringLiteral("100%");
  const double p = 100.0 * double(fresh) / double(nodes);
  if (p < 1) return QStringLiteral("<1%");
  return QStringLiteral("%1%").arg(std::clamp(std::lround(p), 1L, 99L));
}

ReviewTracker::ReviewTracker(Session* session, DocumentModel* model)
    : QObject(model), session_(session), model_(model) {
  throttle_.setSingleShot(true);
  connect(&throttle_, &QTimer::timeout, this, [this] {
    if (pending_ && !in_flight_) {
      pending_ = false;
      Read();
    }
  });
  connect(model_, &DocumentModel::reset, this, &ReviewTracker::OnReset);
  // An edit can make marks stale (and changes the node count).
  connect(model_, &DocumentModel::changed, this, [this] { Refresh(); });
  // Another user marked or cleared (the change feed's review events).
  connect(model_, &DocumentModel::reviewsChanged, this, [this] { Refresh(); });
}

void ReviewTracker::OnReset() {
  if (marks_.known && marks_.document != model_->document().toStdString()) Clear();
  Refresh();
}

void ReviewTracker::Clear() {
  const bool had = marks_.known;
  marks_ = ReviewMarks();
  stale_ = true;
  pending_ = false;
  if (had) emit changed();
}

void ReviewTracker::SetActive(bool active) {
  if (active == active_) return;
  active_ = active;
  if (active_ && (stale_ || !marks_.known)) Refresh();
}

void ReviewTracker::Refresh() {
  stale_ = true;
  if (!active_ || model_->document().isEmpty()) return;
  if (in_flight_ || throttle_.isActive()) {
    pending_ = true;
    return;
  }
  Read();
}

void ReviewTracker::Adopt(const v1::ReviewStatus& status) {
  if (status.document() != model_->document().toStdString()) return;
  ReviewMarks m = ReviewMarks::From(status);
  // The answer has the counts, not the marks: keep the marks shown until
  // the read below brings the new ones.
  m.fresh = marks_.fresh;
  marks_ = std::move(m);
  emit changed();
  Refresh();
}

void ReviewTracker::Read() {
  const std::string document = model_->document().toStdString();
  v1::ReviewStatusRequest req;
  req.set_document(document);
  req.set_include_marks(true);
  in_flight_ = true;
  stale_ = false;
  session_->Read<v1::ReviewStatus>(
      [req](client::Client& c) { return c.GetReviewStatus(req); }, this,
      [this, document](client::Result<v1::ReviewStatus> r) {
        in_flight_ = false;
        ++reads_;
        throttle_.start(kThrottleMs);
        // A document closed or replaced meanwhile: the answer is not its.
        if (document != model_->document().toStdString()) return;
        // Background reads stay quiet when they fail (the connection's state
        // is in the status bar); the next one tries again.
        if (!r.ok()) {
          stale_ = true;
          return;
        }
        marks_ = ReviewMarks::From(*r);
        emit changed();
      });
}

QString ReviewTracker::CoverageText(const QString& me) const {
  if (!marks_.known) return QString();
  const ReviewMarks::Coverage* mine = marks_.CoverageOf(me.toStdString());
  return QStringLiteral("reviewed: you %1, team %2, %3 stale")
      .arg(ReviewPercent(mine ? mine->fresh : 0, marks_.nodes),
           ReviewPercent(marks_.any_fresh, marks_.nodes))
      .arg(marks_.StaleNodes().size());
}

QString ReviewTracker::Details() const {
  if (!marks_.known) return QString();
  QStringList lines;
  lines << QStringLiteral("%1 at revision %2; reviewed by anyone: %3 (%4)")
               .arg(Counted(marks_.nodes, "node", "nodes"))
               .arg(marks_.revision)
               .arg(Counted(marks_.any_fresh, "node", "nodes"))
               .arg(ReviewPercent(marks_.any_fresh, marks_.nodes));
  for (const ReviewMarks::Coverage& c : marks_.users)
    lines << QStringLiteral("%1: %2 (%3), %4 stale")
                 .arg(QString::fromStdString(c.user), Counted(c.fresh, "node", "nodes"),
                      ReviewPercent(c.fresh, marks_.nodes))
                 .arg(c.stale);
  for (const ReviewMarks::Stale& g : marks_.stale)
    lines << QStringLiteral("%1's review of %2 is stale: changed by %3 at revision %4")
                 .arg(QString::fromStdString(g.user), Counted(g.nodes.size(), "node", "nodes"),
                      QString::fromStdString(g.changed_by))
                 .arg(g.revision);
  return lines.join(QLatin1Char('\n'));
}

}  // namespace skeletonlab::desktop

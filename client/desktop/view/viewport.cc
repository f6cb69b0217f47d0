#include "client/desktop/view/viewport.h"

#include <QKeySequence>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QPainterPath>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "client/desktop/model/review_marks.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/tools/picking.h"

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
const QColor kOwnSelection(255, 140, 0);
const QColor kAxisColors[3] = {QColor(220, 50, 50), QColor(40, 160, 60), QColor(50, 90, 230)};
const QColor kHot(255, 200, 0);
const QColor kLockedHandle(150, 150, 155);

// A padlock and "locked" at `at` (its top left).
void DrawLockBadge(QPainter& p, QPointF at, const QFont& font) {
  QFontMetrics fm(font);
  const QString text = QStringLiteral("locked");
  QRectF box(at, QSizeF(fm.horizontalAdvance(text) + 26, fm.height() + 6));
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(30, 40, 60, 210));
  p.drawRoundedRect(box, 4, 4);
  QRectF body(box.left() + 6, box.center().y() - 2, 10, 7);
  p.setPen(QPen(Qt::white, 1.6));
  p.setBrush(Qt::NoBrush);
  p.drawArc(QRectF(body.left() + 2, body.top() - 6, 6, 10), 0, 180 * 16);
  p.setBrush(Qt::white);
  p.drawRect(body);
  p.setFont(font);
  p.drawText(QRectF(body.right() + 4, box.top(), box.width(), box.height()), Qt::AlignVCenter,
             text);
}
}  // namespace

Viewport::Viewport(DocumentModel* model, Commander* commander, QWidget* parent)
    : QOpenGLWidget(parent), model_(model), commander_(commander) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  interaction_ = new Interaction(commander, &camera_, this);
  connect(interaction_, &Interaction::repaint, this, qOverload<>(&Viewport::update));
  connect(interaction_->drag(), &DragStream::settled, this, &Viewport::OnDragSettled);
  connect(model_, &DocumentModel::reset, this, &Viewport::OnReset);
  connect(model_, &DocumentModel::changed, this, [this](const ChangeInfo& info) {
    if (info.added || info.removed) highlights_dirty_ = link_length_dirty_ = review_dirty_ = true;
    // Branch highlights follow links, which any change may touch.
    if (!model_->selection().branches.empty()) highlights_dirty_ = true;
    for (const auto& p : model_->others())
      if (!p.selected_branches.empty()) highlights_dirty_ = true;
    interaction_->drag()->Poll(model_->revision());
    update();
  });
  connect(model_, &DocumentModel::selectionChanged, this, [this] {
    highlights_dirty_ = true;
    update();
  });
  connect(model_, &DocumentModel::presenceChanged, this, [this] {
    highlights_dirty_ = true;
    update();
  });
  connect(model_, &DocumentModel::commentsChanged, this, qOverload<>(&Viewport::update));
  connect(model_->review(), &ReviewTracker::changed, this, [this] {
    review_dirty_ = true;
    if (review_visible()) update();
  });
  connect(model_, &DocumentModel::meshChanged, this, [this] {
    mesh_dirty_ = true;
    if (!fitted_ || model_->mesh()) Fit();
    update();
  });
  connect(model_, &DocumentModel::connectionChanged, this, qOverload<>(&Viewport::update));
}

Viewport::~Viewport() {
  if (gl_ready_) {
    makeCurrent();
    renderer_.Release();
    doneCurrent();
  }
}

void Viewport::SetOptions(const Renderer::Options& o) {
  options_ = o;
  update();
}

void Viewport::initializeGL() {
  QString error;
  gl_renderer_name_ = QString::fromLatin1(
      reinterpret_cast<const char*>(context()->functions()->glGetString(GL_RENDERER)));
  if (!renderer_.Initialize(&error)) {
    gl_error_ = error;
    qWarning("skeletonlab-desktop: OpenGL set-up failed: %s", qPrintable(error));
    return;
  }
  gl_ready_ = true;
  highlights_dirty_ = mesh_dirty_ = review_dirty_ = true;
  emit glReady();
}

void Viewport::resizeGL(int w, int h) { camera_.SetViewport(QSize(w, h)); }

void Viewport::OnReset() {
  highlights_dirty_ = link_length_dirty_ = review_dirty_ = true;
  if (!fitted_ && model_->mirror().node_count() > 0) Fit();
  update();
}

void Viewport::OnDragSettled() { update(); }

bool Viewport::UpdateScene() {
  std::array<double, 3> lo{}, hi{};
  bool have = model_->mirror().Bounds(&lo, &hi);
  if (const auto& mesh = model_->mesh()) {
    if (!mesh->positions.empty()) {
      if (!have) {
        lo = mesh->lo;
        hi = mesh->hi;
      } else {
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], mesh->lo[k]);
          hi[k] = std::max(hi[k], mesh->hi[k]);
        }
      }
      have = true;
    }
  }
  if (!have) return false;
  camera_.SetViewport(size());
  camera_.SetScene(lo, hi);
  return true;
}

double Viewport::link_length() {
  if (!link_length_dirty_) return link_length_;
  link_length_dirty_ = false;
  const DocumentMirror& m = model_->mirror();
  const auto& links = m.link_slots();
  const auto& rec = m.records();
  // The median over at most 20 000 links, evenly spread.
  std::vector<float> lengths;
  const std::size_t step = std::max<std::size_t>(1, links.size() / 20000);
  lengths.reserve(links.size() / step + 1);
  for (std::size_t i = 0; i < links.size(); i += step) {
    const NodeRecord& a = rec[links[i][0]];
    const NodeRecord& b = rec[links[i][1]];
    lengths.push_back(std::hypot(a.x - b.x, a.y - b.y, a.z - b.z));
  }
  if (lengths.empty()) return link_length_ = 0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return link_length_ = lengths[lengths.size() / 2];
}

std::size_t Viewport::Fit() {
  if (!UpdateScene()) return 0;
  const DocumentMirror& m = model_->mirror();
  std::vector<QVector3D> points;
  points.reserve(m.node_count());
  double radius_sum = 0;
  for (const NodeRecord& r : m.records()) {
    if (r.kind < 0) continue;
    points.emplace_back(r.x, r.y, r.z);
    radius_sum += r.radius;
  }
  const std::size_t nodes = points.size();
  if (const auto& mesh = model_->mesh()) {
    // Every vertex of a mesh up to 200 000 of them, else evenly spread ones.
    const std::size_t vertices = mesh->positions.size() / 3;
    const std::size_t step = std::max<std::size_t>(1, vertices / 200000);
    for (std::size_t v = 0; v < vertices; v += step)
      points.emplace_back(mesh->positions[3 * v], mesh->positions[3 * v + 1],
                          mesh->positions[3 * v + 2]);
  }
  if (points.empty()) return 0;
  Camera::FrameOptions o;
  o.robust = true;
  // A lone node (or nodes at one place) shows its ball twice over.
  o.min_half_extent =
      std::max(camera_.scene_radius() * 1e-6, nodes ? 2.0 * radius_sum / double(nodes) : 0.0);
  std::vector<char> kept;
  camera_.Frame(points, o, &kept);
  std::size_t left_out = 0;
  for (std::size_t i = 0; i < nodes; ++i) left_out += kept[i] ? 0 : 1;
  fitted_ = true;
  update();
  return left_out;
}

bool Viewport::FrameNodes(const std::vector<std::uint64_t>& ids) {
  const DocumentMirror& m = model_->mirror();
  std::vector<QVector3D> points;
  double max_radius = 0;
  QVector3D lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
  for (std::uint64_t id : ids) {
    if (!m.Has(id)) continue;
    const NodeRecord& r = m.Node(id);
    points.emplace_back(r.x, r.y, r.z);
    max_radius = std::max(max_radius, double(r.radius));
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], points.back()[k]);
      hi[k] = std::max(hi[k], points.back()[k]);
    }
  }
  if (points.empty() || !UpdateScene()) return false;
  Camera::FrameOptions o;
  o.margin = 0.08;
  // Nodes closer together than a typical link (one node, a pair): their
  // surroundings too, two links and their balls across each way.
  const double spread = double((hi - lo).length());
  const double link = link_length();
  o.min_half_extent = std::max(camera_.scene_radius() * 1e-6,
                               spread < link ? std::max(2 * link, 3 * max_radius) : 0.0);
  camera_.Frame(points, o);
  fitted_ = true;
  update();
  return true;
}

bool Viewport::FrameSelection() {
  const DocumentMirror& m = model_->mirror();
  const SelectionSet& sel = model_->selection();
  std::vector<std::uint64_t> ids(sel.nodes.begin(), sel.nodes.end());
  for (const LinkPair& b : sel.branches) {
    if (auto path = m.Branch(b)) ids.insert(ids.end(), path->nodes.begin(), path->nodes.end());
  }
  return FrameNodes(ids);
}

void Viewport::ZoomBy(double factor) {
  camera_.ZoomBy(factor);
  update();
}

void Viewport::SetPreset(Camera::Preset preset) {
  camera_.SetPreset(preset);
  Fit();
}

void Viewport::Flash(const std::vector<std::uint64_t>& nodes) {
  flash_ = nodes;
  flash_timer_.start();
  QTimer::singleShot(2000, this, [this] {
    if (flash_timer_.isValid() && flash_timer_.elapsed() >= 1900) {
      flash_.clear();
      update();
    }
  });
  update();
}

void Viewport::RebuildHighlights() {
  const DocumentMirror& m = model_->mirror();
  std::vector<Renderer::HighlightGroup> groups;
  auto add_group = [&](QColor color, const std::vector<std::uint64_t>& nodes,
                       const std::vector<LinkPair>& branches) {
    Renderer::HighlightGroup g;
    g.color = color;
    for (std::uint64_t id : nodes)
      if (auto s = m.SlotOf(id)) g.node_slots.push_back(*s);
    std::unordered_set<LinkPair, LinkPairHash> seen;
    for (const LinkPair& b : branches) {
      auto path = m.Branch(b);
      if (!path) continue;
      for (const LinkPair& l : path->links) {
        if (!seen.insert(l).second) continue;
        auto sa = m.SlotOf(l.first), sb = m.SlotOf(l.second);
        if (!sa || !sb) continue;
        g.link_slots.push_back(*sa);
        g.link_slots.push_back(*sb);
      }
    }
    if (!g.node_slots.empty() || !g.link_slots.empty()) groups.push_back(std::move(g));
  };
  for (const client::PresenceInfo& p : model_->others()) {
    QColor c(QString::fromStdString(p.color));
    if (!c.isValid()) c = QColor(160, 60, 200);
    add_group(c, p.selected_nodes, p.selected_branches);
  }
  // The caller's own selection is drawn last, over the others'.
  std::vector<std::uint64_t> own(model_->selection().nodes.begin(),
                                 model_->selection().nodes.end());
  add_group(kOwnSelection, own, model_->selection().branches);
  if (!flash_.empty()) add_group(QColor(255, 0, 60), flash_, {});
  renderer_.SetHighlights(std::move(groups));
}

void Viewport::SetReviewMode(bool on) { SetReviewFlag(&review_mode_, on); }

void Viewport::SetShowReview(bool on) { SetReviewFlag(&show_review_, on); }

void Viewport::SetReviewFlag(bool* flag, bool on) {
  if (on == *flag) return;
  *flag = on;
  model_->review()->SetActive(review_visible());
  review_dirty_ = true;
  update();
  emit reviewChanged();
}

void Viewport::RebuildReview() {
  Renderer::ReviewLayer layer;
  review_shown_ = ReviewShown();
  const ReviewMarks& rm = model_->review()->marks();
  if (review_visible() && rm.known && rm.document == model_->document().toStdString()) {
    const DocumentMirror& m = model_->mirror();
    const std::string me = commander_->session()->user().toStdString();
    // The others by name, the caller last (drawn over them).
    std::vector<std::string> users;
    for (const auto& [user, nodes] : rm.fresh)
      if (user != me && !nodes.empty()) users.push_back(user);
    if (auto it = rm.fresh.find(me); it != rm.fresh.end() && !it->second.empty())
      users.push_back(me);
    // Links in a reviewer's colour join two nodes of theirs: the users of
    // each slot as bits (the first 64 reviewers; more share no links).
    std::vector<std::uint64_t> mask(m.records().size(), 0);
    for (std::size_t u = 0; u < users.size(); ++u) {
      Renderer::HighlightGroup g;
      g.color = model_->UserColor(users[u]);
      for (std::uint64_t id : rm.fresh.at(users[u]))
        if (auto slot = m.SlotOf(id)) {
          g.node_slots.push_back(*slot);
          if (u < 64) mask[*slot] |= std::uint64_t(1) << u;
        }
      layer.reviewers.push_back(std::move(g));
    }
    if (!users.empty()) {
      for (const auto& pair : m.link_slots()) {
        std::uint64_t common = mask[pair[0]] & mask[pair[1]];
        for (std::size_t u = 0; common && u < users.size() && u < 64; ++u, common >>= 1)
          if (common & 1) {
            layer.reviewers[u].link_slots.push_back(pair[0]);
            layer.reviewers[u].link_slots.push_back(pair[1]);
          }
      }
    }
    for (std::size_t u = 0; u < users.size(); ++u)
      review_shown_.reviewers.push_back({users[u], layer.reviewers[u].color,
                                         layer.reviewers[u].node_slots.size(),
                                         layer.reviewers[u].link_slots.size() / 2});
    std::vector<char> stale(m.records().size(), 0);
    for (std::uint64_t id : rm.StaleNodes())
      if (auto slot = m.SlotOf(id)) {
        layer.stale_slots.push_back(*slot);
        stale[*slot] = 1;
      }
    if (!layer.stale_slots.empty())
      for (const auto& pair : m.link_slots())
        if (stale[pair[0]] && stale[pair[1]]) {
          layer.stale_link_slots.push_back(pair[0]);
          layer.stale_link_slots.push_back(pair[1]);
        }
    review_shown_.stale = layer.stale_slots.size();
  }
  renderer_.SetReview(std::move(layer));
}

std::optional<Viewport::ReviewTarget> Viewport::ReviewTargetAt(QPoint p) const {
  const DocumentMirror& m = model_->mirror();
  ReviewTarget t;
  if (auto id = PickNode(m, camera_, p, Interaction::kNodeTolerance)) {
    const auto& nb = m.Neighbors(*id);
    // A lone node, or a branching node (it ends several branches): itself.
    if (nb.size() != 1 && nb.size() != 2) {
      t.nodes = {*id};
      return t;
    }
    t.branch = LinkPair(std::min(*id, nb[0]), std::max(*id, nb[0]));
    return t;
  }
  if (auto link = PickLink(m, camera_, p, Interaction::kLinkTolerance)) {
    t.branch = LinkPair(std::min(link->first, link->second), std::max(link->first, link->second));
    return t;
  }
  return std::nullopt;
}

void Viewport::paintGL() {
  if (!gl_ready_) return;
  QElapsedTimer frame_timer;
  frame_timer.start();
  ++frames_;
  camera_.SetViewport(size());
  DocumentMirror& mirror = model_->mutable_mirror();
  renderer_.Sync(mirror);
  if (mesh_dirty_) {
    renderer_.SetMesh(model_->mesh().get());
    mesh_dirty_ = false;
  }
  if (highlights_dirty_ || !flash_.empty()) {
    RebuildHighlights();
    highlights_dirty_ = false;
  }
  if (review_dirty_) {
    RebuildReview();
    review_dirty_ = false;
  }
  DragStream* drag = interaction_->drag();
  if (drag->active()) {
    std::vector<std::uint32_t> slot_list;
    slot_list.reserve(drag->nodes().size());
    for (std::uint64_t id : drag->nodes())
      if (auto s = mirror.SlotOf(id)) slot_list.push_back(*s);
    // The flags are uploaded once per drag (again only if slots changed).
    if (slot_list != moving_slots_) {
      renderer_.SetMoving(slot_list);
      moving_slots_ = std::move(slot_list);
    }
  } else if (!moving_slots_.empty()) {
    renderer_.ClearMoving();
    moving_slots_.clear();
  }
  QMatrix4x4 preview = drag->active() ? drag->Preview(model_->revision()) : QMatrix4x4();
  options_.link_length = float(link_length());
  const qreal dpr = devicePixelRatioF();
  renderer_.Draw(camera_.View(), camera_.Projection(), preview, options_,
                 QSize(int(width() * dpr), int(height() * dpr)));
  if (measuring_) {
    context()->functions()->glFinish();
    ++measure_frames_;
    measure_render_ns_ += frame_timer.nsecsElapsed();
  }
  PaintOverlay();
  if (measuring_) {
    camera_.Orbit(3, 0);
    update();
  }
}

bool Viewport::NodeScreenPosition(std::uint64_t id, QPointF* out) const {
  const DocumentMirror& m = model_->mirror();
  if (!m.Has(id)) return false;
  const NodeRecord& r = m.Node(id);
  double depth = 0;
  *out = camera_.Project(QVector3D(r.x, r.y, r.z), &depth);
  return depth > 0;
}

void Viewport::PaintOverlay() {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const DocumentMirror& m = model_->mirror();
  QFont small = font();
  small.setPointSizeF(small.pointSizeF() * 0.9);

  // Status text when there is nothing to draw.
  QString empty;
  if (model_->document().isEmpty())
    empty = QStringLiteral("No document open. File > Open document (Ctrl+O), or Import (Ctrl+I).");
  else if (!model_->synced())
    empty = QStringLiteral("Loading %1...").arg(model_->document());
  else if (m.node_count() == 0)
    empty = QStringLiteral("Empty document: press A and click to place the first node.");
  if (!empty.isEmpty()) {
    p.setPen(QColor(90, 96, 110));
    p.drawText(rect(), Qt::AlignCenter, empty);
  }

  // Comment markers (unresolved), at their anchor's current position: one
  // per anchor, numbered by its first comment, "+" when more (a thread's
  // replies, other comments) share it.
  struct Marker {
    QVector3D pos;
    int number = 0;
    int more = 0;
  };
  std::map<std::pair<int, LinkPair>, Marker> markers;
  int index = 0;
  for (const auto& [cid, c] : model_->comments()) {
    ++index;
    if (c.resolved) continue;
    QVector3D pos(c.x, c.y, c.z);
    std::pair<int, LinkPair> key;
    if (c.node) {
      key = {0, {*c.node, 0}};
      if (m.Has(*c.node)) {
        const NodeRecord& r = m.Node(*c.node);
        pos = QVector3D(r.x, r.y, r.z);
      }
    } else if (c.branch) {
      key = {1, *c.branch};
      if (m.Has(c.branch->first) && m.Has(c.branch->second)) {
        const NodeRecord& a = m.Node(c.branch->first);
        const NodeRecord& b = m.Node(c.branch->second);
        pos = QVector3D((a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2);
      }
    } else {
      continue;  // document comments live in the panel
    }
    auto [it, first] = markers.try_emplace(key, Marker{pos, index, 0});
    if (!first) ++it->second.more;
  }
  for (const auto& [key, marker] : markers) {
    double depth = 0;
    QPointF s = camera_.Project(marker.pos, &depth);
    if (depth <= 0) continue;
    const QString label =
        QString::number(marker.number) + (marker.more ? QStringLiteral("+") : QString());
    QRectF bubble(s.x() + 6, s.y() - 26,
                  std::max(22, QFontMetrics(small).horizontalAdvance(label) + 10), 16);
    QPainterPath path;
    path.addRoundedRect(bubble, 4, 4);
    path.moveTo(bubble.left() + 3, bubble.bottom());
    path.lineTo(s);
    path.lineTo(bubble.left() + 10, bubble.bottom());
    p.setPen(QPen(QColor(120, 90, 0), 1));
    p.setBrush(QColor(255, 225, 90));
    p.drawPath(path);
    p.setFont(small);
    p.setPen(Qt::black);
    p.drawText(bubble, Qt::AlignCenter, label);
  }

  // Other users: their name beside their selection.
  for (const client::PresenceInfo& u : model_->others()) {
    std::vector<std::uint64_t> ids = u.selected_nodes;
    for (const LinkPair& b : u.selected_branches) {
      ids.push_back(b.first);
      ids.push_back(b.second);
    }
    QVector3D sum;
    int n = 0;
    for (std::uint64_t id : ids) {
      if (!m.Has(id)) continue;
      const NodeRecord& r = m.Node(id);
      sum += QVector3D(r.x, r.y, r.z);
      ++n;
    }
    if (n == 0) continue;
    double depth = 0;
    QPointF s = camera_.Project(sum / float(n), &depth);
    if (depth <= 0) continue;
    QColor c(QString::fromStdString(u.color));
    if (!c.isValid()) c = QColor(160, 60, 200);
    QString name = QString::fromStdString(u.user);
    QFontMetrics fm(small);
    QRectF label(s.x() + 12, s.y() + 8, fm.horizontalAdvance(name) + 10, fm.height() + 4);
    p.setPen(Qt::NoPen);
    p.setBrush(c);
    p.drawRoundedRect(label, 4, 4);
    p.setFont(small);
    p.setPen(c.lightness() > 150 ? Qt::black : Qt::white);
    p.drawText(label, Qt::AlignCenter, name);
  }

  // Flashed nodes (named by a refusal).
  if (!flash_.empty()) {
    p.setPen(QPen(QColor(255, 0, 60), 2.5));
    p.setBrush(Qt::NoBrush);
    for (std::uint64_t id : flash_) {
      QPointF s;
      if (NodeScreenPosition(id, &s)) p.drawEllipse(s, 14, 14);
    }
  }

  // Handles.
  Interaction::HandleGeometry h = interaction_->Handles();
  DragStream* drag = interaction_->drag();
  if (h.visible) {
    QVector3D pivot = h.pivot;
    if (drag->active() && drag->kind() == DragStream::Kind::kTranslate) {
      // The handle travels with the previewed nodes.
      QVector3D sum;
      int n = 0;
      for (std::uint64_t id : drag->nodes()) {
        if (!m.Has(id)) continue;
        const NodeRecord& r = m.Node(id);
        sum += QVector3D(r.x, r.y, r.z);
        ++n;
      }
      if (n > 0) pivot = drag->Preview(model_->revision()).map(sum / float(n));
    }
    QPointF c = camera_.Project(pivot);
    const QVector3D axes[3] = {QVector3D(1, 0, 0), QVector3D(0, 1, 0), QVector3D(0, 0, 1)};
    // A selection with locked nodes: the handle is grey and says so (a press
    // on it explains, and starts no drag).
    auto axis_color = [&](int a) {
      return h.locked ? kLockedHandle : h.hot == a ? kHot : kAxisColors[a];
    };
    if (interaction_->handle() == Interaction::Handle::kMove) {
      for (int a = 0; a < 3; ++a) {
        QPointF e = camera_.Project(pivot + axes[a] * float(h.length));
        QColor col = axis_color(a);
        p.setPen(QPen(col, h.hot == a ? 4 : 3, Qt::SolidLine, Qt::RoundCap));
        p.drawLine(c, e);
        QPointF dir = e - c;
        double len = std::hypot(dir.x(), dir.y());
        if (len > 1) {
          dir /= len;
          QPointF nrm(-dir.y(), dir.x());
          QPolygonF head;
          head << e + dir * 10 << e + nrm * 5 << e - nrm * 5;
          p.setBrush(col);
          p.setPen(Qt::NoPen);
          p.drawPolygon(head);
        }
      }
      p.setPen(QPen(h.hot == 3 && !h.locked ? kHot : QColor(40, 40, 40), 2));
      p.setBrush(QColor(255, 255, 255, 160));
      p.drawRect(QRectF(c.x() - 6, c.y() - 6, 12, 12));
    } else if (interaction_->handle() == Interaction::Handle::kRotate) {
      for (int a = 0; a < 3; ++a) {
        QVector3D u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
        QPolygonF ring;
        for (int i = 0; i <= 64; ++i) {
          double t = 2 * kPi * i / 64;
          ring << camera_.Project(pivot + (u * float(std::cos(t)) + v * float(std::sin(t))) *
                                              float(h.length));
        }
        p.setPen(QPen(axis_color(a), h.hot == a ? 3.5 : 2.2));
        p.setBrush(Qt::NoBrush);
        p.drawPolyline(ring);
      }
    }
    if (h.locked) DrawLockBadge(p, c + QPointF(12, 10), small);
  }

  if (options_.color_by_type && m.node_count() > 0) PaintTypeLegend(p, small);

  // Rubber band.
  if (auto band = interaction_->RubberBand()) {
    p.setPen(QPen(QColor(30, 90, 200), 1, Qt::DashLine));
    p.setBrush(QColor(60, 120, 230, 40));
    p.drawRect(*band);
  }

  // Prompt of the current mode.
  QString prompt = interaction_->Prompt();
  if (prompt.isEmpty() && review_mode_) {
    auto key = [](const char* id) {
      const ActionSpec* a = FindAction(id);
      return a ? QKeySequence(a->shortcut).toString(QKeySequence::NativeText) : QString();
    };
    prompt = QStringLiteral(
                 "Review mode: %1 marks the selection (or the branch under the cursor) "
                 "reviewed, %2 clears your marks, %3 next unreviewed (%4: by anyone)")
                 .arg(key("review.mark"), key("review.clear"), key("review.next"),
                      key("review.next_team"));
  }
  double below_prompt = 10;
  if (!prompt.isEmpty()) {
    // One line, or wrapped when the view is narrower.
    QFontMetrics fm(font());
    const int max_w = std::max(100, width() - 44);
    QRect text =
        fm.boundingRect(QRect(0, 0, max_w, 10000), Qt::AlignCenter | Qt::TextWordWrap, prompt);
    QRectF box(width() / 2.0 - text.width() / 2.0 - 12, 10, text.width() + 24, text.height() + 12);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(30, 40, 60, 200));
    p.drawRoundedRect(box, 6, 6);
    p.setPen(Qt::white);
    p.drawText(box, Qt::AlignCenter | Qt::TextWordWrap, prompt);
    below_prompt = box.bottom() + 8;
  }
  if (review_visible() && m.node_count() > 0) PaintReviewLegend(p, small, below_prompt);

  // Axis triad, bottom left.
  QPointF origin(36, height() - 36);
  const char* names[3] = {"x", "y", "z"};
  const QVector3D axes[3] = {QVector3D(1, 0, 0), QVector3D(0, 1, 0), QVector3D(0, 0, 1)};
  for (int a = 0; a < 3; ++a) {
    QVector3D d = axes[a];
    QPointF e = origin + QPointF(QVector3D::dotProduct(d, camera_.Right()) * 24,
                                 -QVector3D::dotProduct(d, camera_.Up()) * 24);
    p.setPen(QPen(kAxisColors[a], 2));
    p.drawLine(origin, e);
    p.setFont(small);
    p.drawText(e + QPointF(2, -2), QString::fromLatin1(names[a]));
  }
  p.end();
}

void Viewport::PaintReviewLegend(QPainter& p, const QFont& font, double top) {
  const ReviewMarks& rm = model_->review()->marks();
  const std::string me = commander_->session()->user().toStdString();
  struct Row {
    QColor color;
    QString name, value;
    bool dashed;
  };
  std::vector<Row> rows;
  if (!rm.known) {
    rows.push_back(
        {QColor(150, 150, 150), QStringLiteral("reading the marks..."), QString(), false});
  } else {
    // Every user with marks (the caller first), their fresh share.
    std::vector<const ReviewMarks::Coverage*> users;
    for (const ReviewMarks::Coverage& c : rm.users)
      if (c.user == me)
        users.insert(users.begin(), &c);
      else
        users.push_back(&c);
    for (const ReviewMarks::Coverage* c : users) {
      QString name = QString::fromStdString(c->user);
      if (c->user == me) name += QStringLiteral(" (you)");
      rows.push_back({model_->UserColor(c->user), name, ReviewPercent(c->fresh, rm.nodes), false});
    }
    if (users.empty())
      rows.push_back({QColor(150, 150, 150), QStringLiteral("no marks yet"), QString(), false});
    rows.push_back({QColor(90, 96, 110), QStringLiteral("team"),
                    ReviewPercent(rm.any_fresh, rm.nodes), false});
    const std::size_t stale = rm.StaleNodes().size();
    if (stale > 0)
      rows.push_back({QColor(214, 96, 0), QStringLiteral("stale"), QString::number(stale), true});
  }
  QFont bold = font;
  bold.setBold(true);
  QFontMetrics fm(font), fb(bold);
  const int line = std::max(fm.height(), 14) + 3;
  const QString title = QStringLiteral("Reviewed");
  int name_w = fb.horizontalAdvance(title), value_w = 0;
  for (const Row& r : rows) {
    name_w = std::max(name_w, fm.horizontalAdvance(r.name));
    value_w = std::max(value_w, fm.horizontalAdvance(r.value));
  }
  const double w = 10 + 14 + 6 + name_w + 14 + value_w + 10;
  const double h = 8 + line + rows.size() * line + 6;
  // Top left, below the mode's prompt (top centre).
  QRectF box(10, top, w, h);
  p.setPen(QPen(QColor(180, 186, 196), 1));
  p.setBrush(QColor(255, 255, 255, 215));
  p.drawRoundedRect(box, 6, 6);
  p.setFont(bold);
  p.setPen(QColor(40, 44, 52));
  double y = box.top() + 6;
  p.drawText(QRectF(box.left() + 10, y, w - 20, line), Qt::AlignVCenter | Qt::AlignLeft, title);
  p.setFont(font);
  y += line;
  for (const Row& r : rows) {
    QRectF swatch(box.left() + 10, y + line / 2.0 - 6, 12, 12);
    if (r.dashed) {
      p.setPen(QPen(r.color, 2, Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(swatch.adjusted(1, 1, -1, -1));
    } else {
      p.setPen(QPen(r.color.darker(150), 1));
      p.setBrush(r.color);
      p.drawEllipse(swatch);
    }
    p.setPen(QColor(40, 44, 52));
    p.drawText(QRectF(swatch.right() + 6, y, name_w + 4, line), Qt::AlignVCenter | Qt::AlignLeft,
               r.name);
    p.setPen(QColor(100, 106, 118));
    p.drawText(QRectF(box.right() - 10 - value_w - 4, y, value_w + 4, line),
               Qt::AlignVCenter | Qt::AlignRight, r.value);
    y += line;
  }
}

void Viewport::PaintTypeLegend(QPainter& p, const QFont& font) {
  const DocumentMirror& m = model_->mirror();
  struct Row {
    QColor color;
    QString name;
    std::uint64_t count;
    bool square;
  };
  std::vector<Row> rows;
  constexpr std::size_t kMaxRows = 14;
  std::size_t more = 0;
  for (const auto& [type, count] : m.type_counts()) {
    if (rows.size() == kMaxRows) {
      ++more;
      continue;
    }
    rows.push_back({TypeColor(type), QString::fromStdString(TypeName(type)), count, false});
  }
  if (m.locked_count() > 0)
    rows.push_back({QColor(150, 150, 150), QStringLiteral("locked"), m.locked_count(), true});
  if (rows.empty()) return;
  QFont bold = font;
  bold.setBold(true);
  QFontMetrics fm(font), fb(bold);
  const int line = std::max(fm.height(), 14) + 3;
  int name_w = fb.horizontalAdvance(QStringLiteral("Type")), count_w = 0;
  for (const Row& r : rows) {
    name_w = std::max(name_w, fm.horizontalAdvance(r.name));
    count_w = std::max(count_w, fm.horizontalAdvance(QString::number(r.count)));
  }
  QString more_text = more ? QStringLiteral("and %1 more").arg(more) : QString();
  if (more) name_w = std::max(name_w, fm.horizontalAdvance(more_text) - 20);
  const double w = 10 + 14 + 6 + name_w + 14 + count_w + 10;
  const double h = 8 + line + rows.size() * line + (more ? line : 0) + 6;
  QRectF box(width() - w - 10, 10, w, h);
  p.setPen(QPen(QColor(180, 186, 196), 1));
  p.setBrush(QColor(255, 255, 255, 205));
  p.drawRoundedRect(box, 6, 6);
  p.setFont(bold);
  p.setPen(QColor(40, 44, 52));
  double y = box.top() + 6;
  p.drawText(QRectF(box.left() + 10, y, w - 20, line), Qt::AlignVCenter | Qt::AlignLeft,
             QStringLiteral("Type"));
  p.setFont(font);
  y += line;
  for (const Row& r : rows) {
    QRectF swatch(box.left() + 10, y + line / 2.0 - 6, 12, 12);
    p.setPen(QPen(r.color.darker(170), 1));
    p.setBrush(r.color);
    if (r.square) {
      p.setBrush(QColor(26, 26, 33));
      p.drawRect(swatch.adjusted(0.5, 0.5, -0.5, -0.5));
      p.setBrush(r.color);
      p.setPen(Qt::NoPen);
      p.drawRect(swatch.adjusted(3, 3, -3, -3));
    } else {
      p.drawEllipse(swatch);
    }
    p.setPen(QColor(40, 44, 52));
    p.drawText(QRectF(swatch.right() + 6, y, name_w + 4, line), Qt::AlignVCenter | Qt::AlignLeft,
               r.name);
    p.setPen(QColor(100, 106, 118));
    p.drawText(QRectF(box.right() - 10 - count_w - 4, y, count_w + 4, line),
               Qt::AlignVCenter | Qt::AlignRight, QString::number(r.count));
    y += line;
  }
  if (more) {
    p.setPen(QColor(100, 106, 118));
    p.drawText(QRectF(box.left() + 10, y, w - 20, line), Qt::AlignVCenter | Qt::AlignLeft,
               more_text);
  }
}

QImage Viewport::Grab() { return grabFramebuffer(); }

void Viewport::StartMeasuring() {
  measuring_ = true;
  measure_frames_ = 0;
  measure_render_ns_ = 0;
  measure_timer_.start();
  update();
}

double Viewport::StopMeasuring(std::uint64_t* frames, double* render_ms) {
  measuring_ = false;
  double seconds = measure_timer_.elapsed() / 1000.0;
  if (frames) *frames = measure_frames_;
  if (render_ms) *render_ms = measure_frames_ ? measure_render_ns_ / 1e6 / measure_frames_ : 0;
  return seconds > 0 ? measure_frames_ / seconds : 0;
}

void Viewport::mousePressEvent(QMouseEvent* e) {
  setFocus();
  if (!interaction_->MousePress(e)) QOpenGLWidget::mousePressEvent(e);
}

void Viewport::leaveEvent(QEvent* e) {
  mouse_.reset();
  QOpenGLWidget::leaveEvent(e);
}

void Viewport::mouseMoveEvent(QMouseEvent* e) {
  mouse_ = e->pos();
  if (!interaction_->MouseMove(e)) {
    // Hover: name the node under the cursor in the status bar.
    if (e->buttons() == Qt::NoButton && model_->mirror().node_count() <= 200000) {
      auto id = PickNode(model_->mirror(), camera_, e->pos(), Interaction::kNodeTolerance);
      if (id) {
        const DocumentMirror& m = model_->mirror();
        const NodeRecord& r = m.Node(*id);
        QString kind = QString::fromLatin1(KindName(m.Kind(*id)));
        if (m.Type(*id) != 0)
          kind += QStringLiteral(", ") + QString::fromStdString(TypeName(m.Type(*id)));
        QString text = QStringLiteral("node %1 (%2), radius %3, at %4, %5, %6")
                           .arg(*id)
                           .arg(kind)
                           .arg(r.radius, 0, 'g', 4)
                           .arg(r.x, 0, 'g', 5)
                           .arg(r.y, 0, 'g', 5)
                           .arg(r.z, 0, 'g', 5);
        if (m.Locked(*id)) text += QStringLiteral(", locked");
        QStringList tags;
        for (const std::string& t : m.Tags(*id)) tags << QString::fromStdString(t);
        if (!tags.isEmpty()) text += QStringLiteral(", tags: ") + tags.join(QStringLiteral(", "));
        emit hoverChanged(text);
      } else {
        emit hoverChanged(QString());
      }
    }
  }
}

void Viewport::mouseReleaseEvent(QMouseEvent* e) {
  if (!interaction_->MouseRelease(e)) QOpenGLWidget::mouseReleaseEvent(e);
}

void Viewport::wheelEvent(QWheelEvent* e) { interaction_->Wheel(e); }

}  // namespace skeletonlab::desktop

#include "client/desktop/tools/interaction.h"

#include <QStringList>
#include <algorithm>
#include <cmath>

#include "client/desktop/tools/command_parts.h"
#include "client/desktop/tools/picking.h"

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kHandlePixels = 90;  // handle arm length on screen
constexpr int kDragThreshold = 4;     // pixels before a press becomes a drag

const QVector3D kAxes[3] = {QVector3D(1, 0, 0), QVector3D(0, 1, 0), QVector3D(0, 0, 1)};

double DistanceToSegment(QPointF p, QPointF a, QPointF b) {
  QPointF ab = b - a, ap = p - a;
  double len2 = ab.x() * ab.x() + ab.y() * ab.y();
  double t = len2 > 0 ? std::clamp((ap.x() * ab.x() + ap.y() * ab.y()) / len2, 0.0, 1.0) : 0.0;
  QPointF c = a + ab * t;
  return std::hypot(p.x() - c.x(), p.y() - c.y());
}
}  // namespace

Interaction::Interaction(Commander* commander, Camera* camera, QObject* parent)
    : QObject(parent), commander_(commander), camera_(camera), drag_(commander) {
  connect(&drag_, &DragStream::settled, this, &Interaction::repaint);
}

void Interaction::SetMode(Mode mode) {
  if (mode == mode_) return;
  mode_ = mode;
  if (mode_ == Mode::kBranch) SetAddingNode(false);
  emit modeChanged();
  emit repaint();
}

void Interaction::SetHandle(Handle handle) {
  if (handle == handle_) return;
  handle_ = handle;
  if (handle_ != Handle::kNone) SetAddingNode(false);
  emit handleChanged();
  emit repaint();
}

void Interaction::SetAddingNode(bool on) {
  if (on == adding_node_) return;
  adding_node_ = on;
  if (on) CancelPick();
  emit addingNodeChanged();
  emit repaint();
}

void Interaction::BeginPick(std::function<bool(std::uint64_t)> accept,
                            std::function<void(std::uint64_t)> picked, const QString& prompt) {
  SetAddingNode(false);
  pick_accept_ = std::move(accept);
  pick_done_ = std::move(picked);
  pick_prompt_ = prompt;
  emit repaint();
}

void Interaction::CancelPick() {
  pick_accept_ = nullptr;
  pick_done_ = nullptr;
  pick_prompt_.clear();
  emit repaint();
}

QString Interaction::Prompt() const {
  if (pick_done_) return pick_prompt_;
  if (adding_node_) {
    return commander_->model()->selection().nodes.size() == 1 ||
                   commander_->model()->mirror().node_count() == 0
               ? QStringLiteral("Add node: click where the new node goes (Esc ends)")
               : QStringLiteral("Add node: select one node to attach to, then click (Esc ends)");
  }
  return QString();
}

void Interaction::Escape() {
  if (pick_done_) {
    CancelPick();
    return;
  }
  if (adding_node_) {
    SetAddingNode(false);
    return;
  }
  commander_->SelectNone();
}

QVector3D Interaction::SelectionCentroid(bool* ok) const {
  const DocumentMirror& m = commander_->model()->mirror();
  QVector3D sum;
  int n = 0;
  for (std::uint64_t id : commander_->model()->selection().nodes) {
    if (!m.Has(id)) continue;
    const NodeRecord& r = m.Node(id);
    sum += QVector3D(r.x, r.y, r.z);
    ++n;
  }
  *ok = n > 0;
  return n > 0 ? sum / float(n) : QVector3D();
}

std::vector<std::uint64_t> Interaction::LockedSelection() const {
  const DocumentMirror& m = commander_->model()->mirror();
  std::vector<std::uint64_t> out;
  if (m.locked_count() == 0) return out;
  for (std::uint64_t id : commander_->model()->selection().nodes)
    if (m.Locked(id)) out.push_back(id);
  std::sort(out.begin(), out.end());
  return out;
}

Interaction::HandleGeometry Interaction::Handles() const {
  HandleGeometry g;
  if (handle_ == Handle::kNone || mode_ != Mode::kNode) return g;
  if (gesture_ == Gesture::kHandle) {
    g.visible = true;
    g.pivot = drag_pivot_;
    g.length = drag_length_;
    g.hot = drag_part_;
    return g;
  }
  bool ok = false;
  QVector3D c = SelectionCentroid(&ok);
  if (!ok) return g;
  double depth = 0;
  camera_->Project(c, &depth);
  if (depth <= 0) return g;
  g.visible = true;
  g.pivot = c;
  g.length = camera_->WorldPerPixel(depth) * kHandlePixels;
  g.locked = !LockedSelection().empty();
  g.hot = g.locked ? -1 : hot_part_;
  return g;
}

int Interaction::HandlePartAt(QPointF p) const {
  HandleGeometry g = Handles();
  if (!g.visible) return -1;
  QPointF c = camera_->Project(g.pivot);
  if (handle_ == Handle::kMove) {
    if (std::hypot(p.x() - c.x(), p.y() - c.y()) < 9) return 3;
    int best = -1;
    double best_d = 8;
    for (int a = 0; a < 3; ++a) {
      QPointF e = camera_->Project(g.pivot + kAxes[a] * float(g.length));
      double d = DistanceToSegment(p, c, e);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    return best;
  }
  // Rotate: the ring about each axis.
  int best = -1;
  double best_d = 7;
  for (int a = 0; a < 3; ++a) {
    QVector3D u = kAxes[(a + 1) % 3], v = kAxes[(a + 2) % 3];
    QPointF prev = camera_->Project(g.pivot + u * float(g.length));
    for (int i = 1; i <= 48; ++i) {
      double t = 2 * kPi * i / 48;
      QPointF cur = camera_->Project(g.pivot + (u * float(std::cos(t)) + v * float(std::sin(t))) *
                                                   float(g.length));
      double d = DistanceToSegment(p, prev, cur);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
      prev = cur;
    }
  }
  return best;
}

bool Interaction::MousePress(QMouseEvent* e) {
  press_pos_ = last_pos_ = e->pos();
  press_mods_ = e->modifiers();
  if (gesture_ != Gesture::kNone) return true;
  if (e->button() == Qt::RightButton) {
    gesture_ = (e->modifiers() & Qt::ShiftModifier) ? Gesture::kPan : Gesture::kOrbit;
    return true;
  }
  if (e->button() == Qt::MiddleButton) {
    gesture_ = Gesture::kPan;
    return true;
  }
  if (e->button() != Qt::LeftButton) return false;
  if (e->modifiers() & Qt::AltModifier) {
    gesture_ = Gesture::kOrbit;
    return true;
  }
  int part = (pick_done_ || adding_node_) ? -1 : HandlePartAt(e->pos());
  if (part >= 0 && !drag_.active()) {
    // Locked nodes do not move: no drag (whose every step the server would
    // refuse), a message naming them instead.
    std::vector<std::uint64_t> locked = LockedSelection();
    if (!locked.empty()) {
      QStringList ids;
      for (std::size_t i = 0; i < locked.size() && i < 12; ++i) ids << QString::number(locked[i]);
      if (locked.size() > 12) ids << QStringLiteral("%1 more").arg(locked.size() - 12);
      emit commander_->error(
          QStringLiteral("%1: %2 %3 %4 locked and cannot be dragged. Unlock %5 first (Node > "
                         "Unlock, Alt+L), or select only unlocked nodes.")
              .arg(handle_ == Handle::kMove ? QStringLiteral("Move") : QStringLiteral("Rotate"))
              .arg(locked.size() == 1 ? QStringLiteral("node") : QStringLiteral("nodes"))
              .arg(ids.join(QStringLiteral(", ")))
              .arg(locked.size() == 1 ? QStringLiteral("is") : QStringLiteral("are"))
              .arg(locked.size() == 1 ? QStringLiteral("it") : QStringLiteral("them")),
          locked);
      gesture_ = Gesture::kNone;
      return true;
    }
    HandleGeometry g = Handles();
    gesture_ = Gesture::kHandle;
    drag_part_ = part;
    drag_pivot_ = g.pivot;
    drag_length_ = g.length;
    std::vector<std::uint64_t> nodes(commander_->model()->selection().nodes.begin(),
                                     commander_->model()->selection().nodes.end());
    std::sort(nodes.begin(), nodes.end());
    drag_.Begin(handle_ == Handle::kMove ? DragStream::Kind::kTranslate : DragStream::Kind::kRotate,
                std::move(nodes), g.pivot);
    emit repaint();
    return true;
  }
  gesture_ = Gesture::kPending;
  return true;
}

bool Interaction::MouseMove(QMouseEvent* e) {
  QPoint d = e->pos() - last_pos_;
  switch (gesture_) {
    case Gesture::kNone: {
      int part = (handle_ != Handle::kNone) ? HandlePartAt(e->pos()) : -1;
      if (part != hot_part_) {
        hot_part_ = part;
        emit repaint();
      }
      return false;
    }
    case Gesture::kPending:
      if ((e->pos() - press_pos_).manhattanLength() >= kDragThreshold) {
        gesture_ = Gesture::kRubberBand;
        emit repaint();
      }
      break;
    case Gesture::kRubberBand:
      emit repaint();
      break;
    case Gesture::kOrbit:
      camera_->Orbit(d.x(), d.y());
      emit repaint();
      break;
    case Gesture::kPan:
      camera_->Pan(d.x(), d.y());
      emit repaint();
      break;
    case Gesture::kHandle:
      UpdateDrag(e->pos());
      emit repaint();
      break;
  }
  last_pos_ = e->pos();
  return true;
}

void Interaction::UpdateDrag(QPointF p) {
  QPointF c = camera_->Project(drag_pivot_);
  if (handle_ == Handle::kMove || drag_.kind() == DragStream::Kind::kTranslate) {
    QVector3D t;
    if (drag_part_ == 3) {
      t = camera_->OnViewPlane(p, drag_pivot_) - camera_->OnViewPlane(press_pos_, drag_pivot_);
    } else {
      QVector3D axis = kAxes[drag_part_];
      QPointF s = camera_->Project(drag_pivot_ + axis * float(drag_length_)) - c;
      double len2 = s.x() * s.x() + s.y() * s.y();
      if (len2 < 1e-6) return;  // the axis points at the eye
      QPointF m = p - QPointF(press_pos_);
      double k = (m.x() * s.x() + m.y() * s.y()) / len2;
      t = axis * float(k * drag_length_);
    }
    drag_.SetTranslation(t);
  } else {
    QVector3D axis = kAxes[drag_part_];
    double a0 = std::atan2(press_pos_.y() - c.y(), press_pos_.x() - c.x());
    double a1 = std::atan2(p.y() - c.y(), p.x() - c.x());
    double delta = a1 - a0;
    // Screen y points down: a clockwise turn on screen is positive here.
    // Facing the axis, counter-clockwise is the positive rotation.
    double facing = QVector3D::dotProduct(axis, -camera_->Forward()) >= 0 ? 1 : -1;
    double angle = -delta * facing;
    drag_.SetRotation(QQuaternion::fromAxisAndAngle(axis, float(angle * 180 / kPi)));
  }
}

bool Interaction::MouseRelease(QMouseEvent* e) {
  Gesture g = gesture_;
  gesture_ = Gesture::kNone;
  switch (g) {
    case Gesture::kNone:
      return false;
    case Gesture::kPending:
      Click(e->pos(), press_mods_);
      break;
    case Gesture::kRubberBand:
      last_pos_ = e->pos();
      FinishRubberBand(press_mods_);
      break;
    case Gesture::kHandle:
      UpdateDrag(e->pos());
      drag_.End();
      drag_.Poll(commander_->model()->revision());
      break;
    case Gesture::kOrbit:
    case Gesture::kPan:
      break;
  }
  emit repaint();
  return true;
}

bool Interaction::Wheel(QWheelEvent* e) {
  double steps = e->angleDelta().y() / 120.0;
  camera_->ZoomAt(e->position(), steps);
  emit repaint();
  return true;
}

std::optional<QRect> Interaction::RubberBand() const {
  if (gesture_ != Gesture::kRubberBand) return std::nullopt;
  return QRect(press_pos_, last_pos_).normalized();
}

void Interaction::Click(QPointF p, Qt::KeyboardModifiers mods) {
  const DocumentMirror& m = commander_->model()->mirror();
  if (pick_done_) {
    auto node = PickNode(m, *camera_, p, kNodeTolerance);
    if (node && (!pick_accept_ || pick_accept_(*node))) {
      auto done = pick_done_;
      CancelPick();
      done(*node);
    }
    return;
  }
  if (adding_node_) {
    AddNodeAt(p);
    return;
  }
  using Mode_ = v1::SetSelectionRequest;
  auto mode = (mods & Qt::ShiftModifier)     ? Mode_::ADD
              : (mods & Qt::ControlModifier) ? Mode_::TOGGLE
                                             : Mode_::REPLACE;
  if (mode_ == Mode::kNode) {
    auto node = PickNode(m, *camera_, p, kNodeTolerance);
    if (node)
      commander_->SelectNodes({*node}, mode);
    else if (mode == Mode_::REPLACE && !commander_->model()->selection().empty())
      commander_->SelectNone();
  } else {
    auto link = PickLink(m, *camera_, p, kLinkTolerance);
    if (link)
      commander_->SelectBranches({*link}, mode);
    else if (mode == Mode_::REPLACE && !commander_->model()->selection().empty())
      commander_->SelectNone();
  }
}

void Interaction::FinishRubberBand(Qt::KeyboardModifiers mods) {
  QRect r = QRect(press_pos_, last_pos_).normalized();
  using Mode_ = v1::SetSelectionRequest;
  auto mode = (mods & Qt::ShiftModifier)     ? Mode_::ADD
              : (mods & Qt::ControlModifier) ? Mode_::REMOVE
                                             : Mode_::REPLACE;
  const DocumentMirror& m = commander_->model()->mirror();
  if (mode_ == Mode::kNode)
    commander_->SelectNodes(NodesInRect(m, *camera_, r), mode);
  else
    commander_->SelectBranches(BranchesInRect(m, *camera_, r), mode);
}

void Interaction::AddNodeAt(QPointF p) {
  DocumentModel* model = commander_->model();
  const DocumentMirror& m = model->mirror();
  v1::Command cmd;
  v1::AddNodeOp* op = cmd.mutable_add_node();
  QVector3D plane_point = camera_->target();
  if (m.node_count() > 0) {
    if (model->selection().nodes.size() != 1) {
      emit commander_->error(
          QStringLiteral("Add node: select exactly one node to attach the new node to."), {});
      return;
    }
    std::uint64_t anchor = *model->selection().nodes.begin();
    if (!m.Has(anchor)) return;
    const NodeRecord& r = m.Node(anchor);
    plane_point = QVector3D(r.x, r.y, r.z);
    op->set_anchor(anchor);
  }
  QVector3D pos = camera_->OnViewPlane(p, plane_point);
  *op->mutable_position() = Vec(pos);
  if (m.node_count() == 0) {
    // A first node gets a radius that fits the view.
    op->set_radius(camera_->WorldPerPixel(camera_->distance()) * 12);
  }
  commander_->Apply({std::move(cmd)}, QStringLiteral("Add node"), {},
                    [this](const client::Result<v1::ApplyCommandsResponse>& r) {
                      if (!r.ok() || r->delta().added_nodes_size() == 0) return;
                      // The new node becomes the anchor of the next click.
                      commander_->SelectNodes({r->delta().added_nodes(0).id()},
                                              v1::SetSelectionRequest::REPLACE);
                    });
}

}  // namespace skeletonlab::desktop

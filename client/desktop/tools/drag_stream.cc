#include "client/desktop/tools/drag_stream.h"

#include <QDateTime>
#include <cmath>

#include "client/desktop/model/document_model.h"

namespace skeletonlab::desktop {

DragStream::DragStream(Commander* commander, QObject* parent)
    : QObject(parent), commander_(commander) {}

void DragStream::Begin(Kind kind, std::vector<std::uint64_t> nodes, QVector3D pivot) {
  kind_ = kind;
  nodes_ = std::move(nodes);
  pivot_ = pivot;
  begun_ = true;
  ended_ = failed_ = in_flight_ = false;
  total_t_ = sent_t_ = QVector3D();
  total_q_ = sent_q_ = QQuaternion();
  acks_.clear();
  commands_sent_ = 0;
  ++drags_;
  merge_key_ = "drag-" + std::to_string(QDateTime::currentMSecsSinceEpoch()) + "-" +
               std::to_string(drags_) + "-" +
               std::to_string(reinterpret_cast<std::uintptr_t>(this) & 0xffffff);
}

void DragStream::SetTranslation(QVector3D total) {
  if (!begun_ || ended_ || failed_) return;
  total_t_ = total;
  Flush();
}

void DragStream::SetRotation(QQuaternion total) {
  if (!begun_ || ended_ || failed_) return;
  total_q_ = total.normalized();
  Flush();
}

void DragStream::End() {
  if (!begun_) return;
  ended_ = true;
  Flush();
}

bool DragStream::HasRemainder() const {
  if (kind_ == Kind::kTranslate) return (total_t_ - sent_t_).lengthSquared() > 0;
  QQuaternion step = (total_q_ * sent_q_.conjugated()).normalized();
  return std::abs(step.scalar()) <= 1.0f - 1e-7f;
}

void DragStream::Flush() {
  if (in_flight_ || failed_ || nodes_.empty() || !HasRemainder()) return;
  v1::Command cmd;
  QVector3D next_t = total_t_;
  QQuaternion next_q = total_q_;
  if (kind_ == Kind::kTranslate) {
    QVector3D step = total_t_ - sent_t_;
    v1::MoveOp* m = cmd.mutable_move();
    for (std::uint64_t n : nodes_) m->add_nodes(n);
    m->mutable_translation()->set_x(step.x());
    m->mutable_translation()->set_y(step.y());
    m->mutable_translation()->set_z(step.z());
  } else {
    // The increment that takes the sent rotation to the total one.
    QQuaternion step = (total_q_ * sent_q_.conjugated()).normalized();
    v1::TransformOp* t = cmd.mutable_transform();
    for (std::uint64_t n : nodes_) t->add_nodes(n);
    v1::Quaternion* q = t->mutable_rotation()->mutable_quaternion();
    q->set_w(step.scalar());
    q->set_x(step.x());
    q->set_y(step.y());
    q->set_z(step.z());
    t->mutable_pivot()->set_x(pivot_.x());
    t->mutable_pivot()->set_y(pivot_.y());
    t->mutable_pivot()->set_z(pivot_.z());
  }
  in_flight_ = true;
  ++commands_sent_;
  Commander::ApplyOptions o;
  o.merge_key = merge_key_;
  o.quiet = false;
  commander_->Apply({std::move(cmd)},
                    kind_ == Kind::kTranslate ? QStringLiteral("Move") : QStringLiteral("Rotate"),
                    o, [this, next_t, next_q](const client::Result<v1::ApplyCommandsResponse>& r) {
                      in_flight_ = false;
                      if (!r.ok()) {
                        // The server keeps what it accepted; so does the preview.
                        failed_ = true;
                        total_t_ = sent_t_;
                        total_q_ = sent_q_;
                        Poll(0);
                        return;
                      }
                      sent_t_ = next_t;
                      sent_q_ = next_q;
                      acks_.push_back({r->revision(), next_t, next_q});
                      Flush();
                      // The change feed may have shown this revision before
                      // the reply came: settle now rather than wait for a
                      // change that has already happened.
                      Poll(commander_->model()->revision());
                    });
}

QMatrix4x4 DragStream::Preview(std::uint64_t mirror_revision) const {
  QMatrix4x4 m;
  if (!begun_) return m;
  // What the mirror already shows: the latest acknowledgement it contains.
  QVector3D seen_t;
  QQuaternion seen_q;
  for (const Ack& a : acks_) {
    if (a.revision > mirror_revision) break;
    seen_t = a.translation;
    seen_q = a.rotation;
  }
  if (kind_ == Kind::kTranslate) {
    m.translate(total_t_ - seen_t);
  } else {
    m.translate(pivot_);
    m.rotate((total_q_ * seen_q.conjugated()).normalized());
    m.translate(-pivot_);
  }
  return m;
}

void DragStream::Poll(std::uint64_t mirror_revision) {
  if (!begun_ || in_flight_) return;
  if (!ended_ && !failed_) return;
  // Settled once the mirror contains the last acknowledgement (a failed drag
  // settles at once: its preview already equals what was accepted).
  if (!failed_) {
    if (!acks_.empty() && acks_.back().revision > mirror_revision) return;
    if (HasRemainder()) return;
  } else if (!acks_.empty() && acks_.back().revision > mirror_revision) {
    return;
  }
  begun_ = false;
  emit settled();
}

}  // namespace skeletonlab::desktop

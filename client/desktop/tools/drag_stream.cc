#include "client/desktop/tools/drag_stream.h"

#include <QDateTime>
#include <QPointer>
#include <cmath>
#include <cstdint>

#include "client/desktop/model/document_model.h"
#include "client/desktop/tools/command_parts.h"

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
  total_s_ = sent_s_ = 0;
  acks_.clear();
  commands_sent_ = 0;
  ++drags_;
  merge_key_ = "drag-" + std::to_string(QDateTime::currentMSecsSinceEpoch()) + "-" +
               std::to_string(drags_) + "-" +
               std::to_string(reinterpret_cast<std::uintptr_t>(this) & 0xffffff);
}

void DragStream::BeginSlide(std::uint64_t node, double t) {
  Begin(Kind::kSlide, {node});
  total_s_ = sent_s_ = t;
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

void DragStream::SetSlide(double t) {
  if (!begun_ || ended_ || failed_) return;
  total_s_ = t;
  Flush();
}

void DragStream::End() {
  if (!begun_) return;
  ended_ = true;
  Flush();
  Poll(commander_->model()->revision());
}

bool DragStream::HasRemainder() const {
  switch (kind_) {
    case Kind::kTranslate:
      return (total_t_ - sent_t_).lengthSquared() > 0;
    case Kind::kRotate: {
      QQuaternion step = (total_q_ * sent_q_.conjugated()).normalized();
      return std::abs(step.scalar()) <= 1.0f - 1e-7f;
    }
    case Kind::kSlide:
      return total_s_ != sent_s_;
  }
  return false;
}

v1::Command DragStream::Next() const {
  v1::Command cmd;
  switch (kind_) {
    case Kind::kTranslate: {
      v1::MoveOp* m = cmd.mutable_move();
      AddNodes(m, nodes_);
      *m->mutable_translation() = Vec(total_t_ - sent_t_);
      break;
    }
    case Kind::kRotate: {
      // The increment that takes the sent rotation to the total one.
      v1::TransformOp* t = cmd.mutable_transform();
      AddNodes(t, nodes_);
      *t->mutable_rotation() = Rotation((total_q_ * sent_q_.conjugated()).normalized());
      *t->mutable_pivot() = Vec(pivot_);
      break;
    }
    case Kind::kSlide: {
      v1::SlideOp* s = cmd.mutable_slide();
      s->set_node(nodes_.front());
      s->set_t(total_s_);
      break;
    }
  }
  return cmd;
}

void DragStream::Flush() {
  if (in_flight_ || failed_ || nodes_.empty() || !HasRemainder()) return;
  QVector3D next_t = total_t_;
  QQuaternion next_q = total_q_;
  double next_s = total_s_;
  in_flight_ = true;
  ++commands_sent_;
  Commander::ApplyOptions o;
  o.merge_key = merge_key_;
  o.quiet = false;
  static const QString kLabels[] = {QStringLiteral("Move"), QStringLiteral("Rotate"),
                                    QStringLiteral("Slide")};
  // The stream may go before the answer comes (a closed slide dialog).
  QPointer<DragStream> self(this);
  commander_->Apply(
      {Next()}, kLabels[int(kind_)], o,
      [self, next_t, next_q, next_s](const client::Result<v1::ApplyCommandsResponse>& r) {
        if (!self) return;
        self->in_flight_ = false;
        if (!r.ok()) {
          // The server keeps what it accepted; so does the preview. A drag
          // stops there; a slide dialog stays open, so the next position of
          // its slider is sent again (as before the streamers were one).
          if (self->kind_ != Kind::kSlide) self->failed_ = true;
          self->total_t_ = self->sent_t_;
          self->total_q_ = self->sent_q_;
          self->total_s_ = self->sent_s_;
          self->Poll(0);
          return;
        }
        self->sent_t_ = next_t;
        self->sent_q_ = next_q;
        self->sent_s_ = next_s;
        self->acks_.push_back({r->revision(), next_t, next_q, next_s});
        self->Flush();
        // The change feed may have shown this revision before the reply came:
        // settle now rather than wait for a change that has already happened.
        self->Poll(self->commander_->model()->revision());
      });
}

QMatrix4x4 DragStream::Preview(std::uint64_t mirror_revision) const {
  QMatrix4x4 m;
  if (!begun_ || kind_ == Kind::kSlide) return m;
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
  // A slide has no preview: it settles once everything is answered.
  if (kind_ == Kind::kSlide) mirror_revision = UINT64_MAX;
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

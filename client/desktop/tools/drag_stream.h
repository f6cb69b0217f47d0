// DragStream: a move or rotate handle drag sent to the server as a stream of
// commands that share one merge key, so that the whole drag is one undo step.
//
// The gesture sets the drag's total motion as often as the mouse moves; the
// stream keeps at most one command in flight and sends, whenever the last one
// is answered, the increment between what was sent and the current total
// (`move` for translations; `transform` with the drag's fixed pivot for
// rotations). Intermediate positions are thereby coalesced and the server is
// never flooded.
//
// The view previews: Preview(revision) is the motion still to be seen on top
// of the mirror at `revision`: the total minus what the server acknowledged at
// or before that revision. When the drag has ended, every command is answered
// and the mirror has caught up, the preview is the identity and the nodes are
// exactly where the server put them. A refused command ends the stream; the
// preview falls back to what the server accepted (the nodes snap back).
//
// Thread-safety: interface thread only.
#pragma once

#include <QMatrix4x4>
#include <QObject>
#include <QQuaternion>
#include <QVector3D>
#include <deque>
#include <string>
#include <vector>

#include "client/desktop/tools/commander.h"

namespace skeletonlab::desktop {

class DragStream : public QObject {
  Q_OBJECT
 public:
  enum class Kind { kTranslate, kRotate };

  explicit DragStream(Commander* commander, QObject* parent = nullptr);

  // Starts a drag of `nodes`; rotations turn about `pivot`.
  void Begin(Kind kind, std::vector<std::uint64_t> nodes, QVector3D pivot);
  // The drag's total motion so far (replaces the previous total).
  void SetTranslation(QVector3D total);
  void SetRotation(QQuaternion total);
  // The mouse was released: the remainder is sent, then the stream drains.
  void End();

  // Begun and not yet settled (commands in flight or not yet in the mirror).
  bool active() const { return begun_; }
  bool ended() const { return ended_; }
  bool failed() const { return failed_; }
  Kind kind() const { return kind_; }
  const std::vector<std::uint64_t>& nodes() const { return nodes_; }
  QVector3D pivot() const { return pivot_; }
  const std::string& merge_key() const { return merge_key_; }
  int commands_sent() const { return commands_sent_; }

  // The transform to draw the dragged nodes with, over the mirror at
  // `mirror_revision`.
  QMatrix4x4 Preview(std::uint64_t mirror_revision) const;
  // Called when the mirror advanced: finishes the drag once it has settled.
  void Poll(std::uint64_t mirror_revision);

 signals:
  void settled();

 private:
  struct Ack {
    std::uint64_t revision;
    QVector3D translation;
    QQuaternion rotation;
  };
  void Flush();
  bool HasRemainder() const;

  Commander* commander_;
  Kind kind_ = Kind::kTranslate;
  bool begun_ = false, ended_ = false, failed_ = false, in_flight_ = false;
  std::vector<std::uint64_t> nodes_;
  QVector3D pivot_;
  std::string merge_key_;
  QVector3D total_t_, sent_t_;
  QQuaternion total_q_, sent_q_;
  std::deque<Ack> acks_;
  int commands_sent_ = 0;
  int drags_ = 0;
};

}  // namespace skeletonlab::desktop

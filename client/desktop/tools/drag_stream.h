// DragStream: a continuous gesture sent to the server as a stream of commands
// that share one merge key, so that the whole gesture is one undo step: a
// move or rotate handle drag, or a joint slid with the slide dialog's slider.
//
// The gesture sets its total as often as the mouse moves; the stream keeps at
// most one command in flight and sends, whenever the last one is answered,
// what takes the server from what was sent to the current total: the
// increment for drags (`move` for translations; `transform` with the drag's
// fixed pivot for rotations), the newest position for a slide (`slide`, whose
// t is absolute). Intermediate positions are thereby coalesced and the server
// is never flooded. The commands are built with tools/command_parts.h.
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
  enum class Kind { kTranslate, kRotate, kSlide };

  explicit DragStream(Commander* commander, QObject* parent = nullptr);

  // Starts a drag of `nodes`; rotations turn about `pivot`.
  void Begin(Kind kind, std::vector<std::uint64_t> nodes, QVector3D pivot = {});
  // Starts sliding the joint `node`, now at `t`.
  void BeginSlide(std::uint64_t node, double t);
  // The drag's total motion so far (replaces the previous total).
  void SetTranslation(QVector3D total);
  void SetRotation(QQuaternion total);
  // The slide's position (t in [0, 1]).
  void SetSlide(double t);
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
  // `mirror_revision` (the identity for a slide: the dialog shows it).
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
    double slide;
  };
  void Flush();
  bool HasRemainder() const;
  v1::Command Next() const;

  Commander* commander_;
  Kind kind_ = Kind::kTranslate;
  bool begun_ = false, ended_ = false, failed_ = false, in_flight_ = false;
  std::vector<std::uint64_t> nodes_;
  QVector3D pivot_;
  std::string merge_key_;
  QVector3D total_t_, sent_t_;
  QQuaternion total_q_, sent_q_;
  double total_s_ = 0, sent_s_ = 0;
  std::deque<Ack> acks_;
  int commands_sent_ = 0;
  int drags_ = 0;
};

}  // namespace skeletonlab::desktop

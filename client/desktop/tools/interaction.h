// Interaction: mouse gestures in the viewport turned into camera motion and
// commands.
//
//   left click            select the node (node mode) or branch (branch mode)
//                         under the cursor; Shift adds, Ctrl toggles; on
//                         nothing, clears the selection
//   left drag             rubber band; Shift adds, Ctrl removes
//   left drag on handle   move handle (W): along an axis, or in the view plane
//                         from the centre square; rotate handle (E): about an
//                         axis. Streamed with one merge key (one undo step).
//                         A selection with locked nodes shows a grey handle
//                         marked "locked"; a press on it starts no drag and
//                         says which nodes are locked.
//   right drag            orbit (also Alt + left drag)
//   middle drag           pan (also Shift + right drag)
//   wheel                 zoom towards the cursor
//   add-node mode (A)     each left click adds a node linked to the selected
//                         node, on the plane through it facing the camera, and
//                         selects it (so clicks draw a chain); Esc ends
//   pick mode             a dialog asks for a node in the view (the neighbour
//                         that receives a branching node's links): the next
//                         click on an accepted node answers it
// Picking tolerances are in pixels.
//
// Thread-safety: interface thread only.
#pragma once

#include <QMouseEvent>
#include <QObject>
#include <QPoint>
#include <QRect>
#include <QVector3D>
#include <QWheelEvent>
#include <functional>
#include <optional>

#include "client/desktop/tools/commander.h"
#include "client/desktop/tools/drag_stream.h"
#include "client/desktop/view/camera.h"

namespace skeletonlab::desktop {

class Interaction : public QObject {
  Q_OBJECT
 public:
  enum class Mode { kNode, kBranch };
  enum class Handle { kNone, kMove, kRotate };
  // Handle parts: axes 0..2 (x, y, z), 3 the centre (free move).
  struct HandleGeometry {
    bool visible = false;
    QVector3D pivot;
    double length = 0;  // model units
    int hot = -1;       // the part under the cursor or being dragged
    bool locked = false;  // a selected node is locked: the handle does not drag
  };

  Interaction(Commander* commander, Camera* camera, QObject* parent = nullptr);

  Mode mode() const { return mode_; }
  void SetMode(Mode mode);
  Handle handle() const { return handle_; }
  void SetHandle(Handle handle);
  bool adding_node() const { return adding_node_; }
  void SetAddingNode(bool on);
  // Asks for a node in the view; `accept` filters, `picked` receives it.
  void BeginPick(std::function<bool(std::uint64_t)> accept,
                 std::function<void(std::uint64_t)> picked, const QString& prompt);
  void CancelPick();
  bool picking() const { return static_cast<bool>(pick_done_); }
  // What the overlay should tell the user now (empty: nothing).
  QString Prompt() const;

  // From the viewport. Return true when the event was used.
  bool MousePress(QMouseEvent* e);
  bool MouseMove(QMouseEvent* e);
  bool MouseRelease(QMouseEvent* e);
  bool Wheel(QWheelEvent* e);
  // Esc: ends add-node or pick mode; otherwise clears the selection.
  void Escape();

  HandleGeometry Handles() const;
  std::optional<QRect> RubberBand() const;
  DragStream* drag() { return &drag_; }
  const DragStream* drag() const { return &drag_; }
  std::optional<std::uint64_t> hovered_node() const { return hovered_; }

  // Pixel tolerances.
  static constexpr double kNodeTolerance = 9;
  static constexpr double kLinkTolerance = 6;

 signals:
  void repaint();
  void modeChanged();
  void handleChanged();
  void addingNodeChanged();

 private:
  int HandlePartAt(QPointF p) const;
  void Click(QPointF p, Qt::KeyboardModifiers mods);
  void FinishRubberBand(Qt::KeyboardModifiers mods);
  void AddNodeAt(QPointF p);
  void UpdateDrag(QPointF p);
  QVector3D SelectionCentroid(bool* ok) const;
  // The selected nodes that are locked, sorted.
  std::vector<std::uint64_t> LockedSelection() const;

  enum class Gesture { kNone, kPending, kRubberBand, kOrbit, kPan, kHandle };

  Commander* commander_;
  Camera* camera_;
  DragStream drag_;
  Mode mode_ = Mode::kNode;
  Handle handle_ = Handle::kNone;
  bool adding_node_ = false;
  std::function<bool(std::uint64_t)> pick_accept_;
  std::function<void(std::uint64_t)> pick_done_;
  QString pick_prompt_;

  Gesture gesture_ = Gesture::kNone;
  QPoint press_pos_, last_pos_;
  Qt::KeyboardModifiers press_mods_;
  int drag_part_ = -1;
  int hot_part_ = -1;
  QVector3D drag_pivot_;
  double drag_length_ = 0;
  std::optional<std::uint64_t> hovered_;
};

}  // namespace skeletonlab::desktop

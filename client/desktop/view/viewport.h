// Viewport: the 3D view (QOpenGLWidget). It draws the DocumentModel through
// the Renderer, overlays with QPainter what is text or a gesture (handles, the
// rubber band, other users' names beside their selections, comment markers,
// prompts, an axis triad, the legend of the types when colouring by type,
// the reviewers' legend when review marks are shown), and hands mouse input
// to the Interaction.
//
// Review marks (the model's ReviewTracker) are drawn in review mode or when
// "show review marks" is on: each reviewer's fresh marks in the reviewer's
// presence colour (DocumentModel::UserColor), the caller's over the others',
// and stale marks as dashed rings.
//
// It repaints only when something changed (a model signal, a gesture, a
// camera motion); FrameStats measures the frame rate over a continuous
// repaint for --measure-fps.
//
// Thread-safety: interface thread only.
#pragma once

#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLWidget>
#include <QPainter>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "client/desktop/model/document_model.h"
#include "client/desktop/tools/interaction.h"
#include "client/desktop/view/camera.h"
#include "client/desktop/view/renderer.h"

namespace skeletonlab::desktop {

class Viewport : public QOpenGLWidget {
  Q_OBJECT
 public:
  Viewport(DocumentModel* model, Commander* commander, QWidget* parent = nullptr);
  ~Viewport() override;

  Camera& camera() { return camera_; }
  Interaction* interaction() { return interaction_; }
  Renderer::Options& options() { return options_; }
  void SetOptions(const Renderer::Options& o);

  // Fits the camera to the document and its mesh, in the current direction:
  // every node and mesh vertex as close as the view allows (in perspective,
  // each at its own depth), except far outliers (a handful of nodes or mesh
  // parts that would leave the rest a clump in the middle; see
  // Camera::FrameOptions). Returns how many nodes were left out.
  std::size_t Fit();
  // Frames the nodes of `ids` that the document has (nodes closer together
  // than the typical link, a single node, with their surroundings: two
  // links, and three times their radius, each way). False, changing
  // nothing, when it has none of them.
  bool FrameNodes(const std::vector<std::uint64_t>& ids);
  // Frames the caller's selection: its nodes and every node of its
  // branches. False when nothing is selected.
  bool FrameSelection();
  // Multiplies the zoom by `factor` (> 1 closer), about the view's centre.
  void ZoomBy(double factor);
  void SetPreset(Camera::Preset preset);
  // The document's typical link length (the median, model units; 0 without
  // links): the spacing the node markers keep.
  double link_length();
  // Briefly marks nodes (the ones a refusal named).
  void Flash(const std::vector<std::uint64_t>& nodes);

  // The last drawn frame, rendered now.
  QImage Grab();
  // Frames drawn, and a continuous-repaint measurement.
  std::uint64_t frames() const { return frames_; }
  void StartMeasuring();
  // Frames per second since StartMeasuring, as shown in the window (each
  // frame finished on the GPU); *render_ms is the mean time of drawing one
  // frame (the rest is Qt composing the widget into the window).
  double StopMeasuring(std::uint64_t* frames, double* render_ms = nullptr);
  bool gl_ready() const { return gl_ready_; }
  const QString& gl_error() const { return gl_error_; }
  QString gl_renderer_name() const { return gl_renderer_name_; }

  // Screen position of a node (for tests and the overlay); false when unknown.
  bool NodeScreenPosition(std::uint64_t id, QPointF* out) const;

  // Review mode and the "show review marks" toggle; either shows the marks
  // (and keeps the model's ReviewTracker reading them).
  bool review_mode() const { return review_mode_; }
  void SetReviewMode(bool on);
  bool show_review() const { return show_review_; }
  void SetShowReview(bool on);
  bool review_visible() const { return review_mode_ || show_review_; }
  // What the review layer draws, as last built (for tests and the legend):
  // per reviewer, in drawing order, the colour and the nodes and links drawn.
  struct ReviewShown {
    struct Reviewer {
      std::string user;
      QColor color;
      std::size_t nodes = 0, links = 0;
    };
    std::vector<Reviewer> reviewers;
    std::size_t stale = 0;  // nodes with a dashed ring
  };
  const ReviewShown& review_shown() const { return review_shown_; }
  // Where the mouse last moved over the view; nullopt once it left.
  std::optional<QPoint> mouse_position() const { return mouse_; }
  // What marking "there" means with nothing selected: the branch under
  // `p` (its link), or a lone node; nullopt for neither.
  struct ReviewTarget {
    std::optional<LinkPair> branch;
    std::vector<std::uint64_t> nodes;
  };
  std::optional<ReviewTarget> ReviewTargetAt(QPoint p) const;

 signals:
  void glReady();
  void hoverChanged(const QString& text);
  // Review mode or the review toggle changed.
  void reviewChanged();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  void RebuildHighlights();
  void RebuildReview();
  // The reviewers with their colours and coverage, and the stale marks, top
  // left from `top` (below the prompt, where review mode says its keys).
  void PaintReviewLegend(QPainter& p, const QFont& font, double top);
  void PaintOverlay();
  // By type: the types present (names, "type N" for custom ones) with their
  // counts and colours, and the locked nodes, top right.
  void PaintTypeLegend(QPainter& p, const QFont& font);
  void OnReset();
  void OnDragSettled();
  // The scene's bounds (nodes' balls and mesh) into the camera; false when
  // there is nothing.
  bool UpdateScene();

  DocumentModel* model_;
  Commander* commander_;
  Camera camera_;
  Interaction* interaction_;
  Renderer renderer_;
  Renderer::Options options_;
  bool gl_ready_ = false;
  QString gl_error_;
  QString gl_renderer_name_;
  bool highlights_dirty_ = true;
  // Sets review mode or "show review marks" (either draws the marks).
  void SetReviewFlag(bool* flag, bool on);
  bool review_mode_ = false, show_review_ = false;
  bool review_dirty_ = true;
  ReviewShown review_shown_;
  std::optional<QPoint> mouse_;
  bool mesh_dirty_ = true;
  std::vector<std::uint32_t> moving_slots_;
  bool fitted_ = false;
  bool link_length_dirty_ = true;
  double link_length_ = 0;
  std::vector<std::uint64_t> flash_;
  QElapsedTimer flash_timer_;
  std::uint64_t frames_ = 0;
  bool measuring_ = false;
  QElapsedTimer measure_timer_;
  std::uint64_t measure_frames_ = 0;
  std::int64_t measure_render_ns_ = 0;
};

}  // namespace skeletonlab::desktop

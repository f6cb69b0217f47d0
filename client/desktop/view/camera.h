// Camera: an orbit camera around a target point, with the presets the paper's
// users asked for (front, side, top) and a framing of any set of points (the
// whole document, the selection, --focus).
//
// Conventions: y is up. Front looks at the scene from +z, side from +x, top
// from +y. Yaw turns about the vertical axis, pitch tilts towards the top
// view (clamped to [-90°, 90°]); angles in radians, distances in model units,
// screen positions in device-independent pixels with (0, 0) at the top left.
#pragma once

#include <QMatrix4x4>
#include <QPointF>
#include <QSize>
#include <QVector3D>
#include <array>
#include <vector>

namespace skeletonlab::desktop {

class Camera {
 public:
  enum class Preset { kFront, kSide, kTop };

  void SetViewport(QSize size) { size_ = size; }
  QSize viewport() const { return size_; }

  // The scene's bounds: they set the near and far planes and the zoom
  // limits, and nothing else (the view does not move).
  void SetScene(const std::array<double, 3>& lo, const std::array<double, 3>& hi);

  struct FrameOptions {
    // Fraction of the view's half width and half height left free on each
    // side.
    double margin = 0.05;
    // Never closer than to show this half extent (model units) across the
    // smaller side of the view: framing one node, or nodes at one place.
    double min_half_extent = 0;
    // Leave out far outliers: the points beyond the `outlier_fraction` and
    // 1 - `outlier_fraction` quantiles of any axis by more than the rest's
    // extent (keeping them would leave the rest at most half the view); the
    // view frames the rest. Needs 100 points or more.
    bool robust = false;
    double outlier_fraction = 0.005;
  };
  // Centres the points in the view and comes as close as lets each of them
  // (at its own depth, in perspective) fall inside the view with the margin,
  // keeping the current direction. Returns how many points were left out as
  // outliers (robust only), and in *kept (optional) 1 for each point framed,
  // 0 for each left out; nothing changes without points.
  std::size_t Frame(const std::vector<QVector3D>& points, const FrameOptions& options,
                    std::vector<char>* kept = nullptr);
  // Multiplies the zoom by `factor` (> 1 closer): the distance is divided by it,
  // within the zoom limits.
  void ZoomBy(double factor);
  void SetPreset(Preset preset);
  // Mouse-driven motion: pixels dragged; zoom steps (> 0 closer).
  void Orbit(double dx_pixels, double dy_pixels);
  void Pan(double dx_pixels, double dy_pixels);
  void Zoom(double steps);
  // Zooms towards a screen point (wheel under the cursor).
  void ZoomAt(QPointF screen, double steps);

  QVector3D target() const { return target_; }
  double distance() const { return distance_; }
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  double scene_radius() const { return scene_radius_; }
  void SetOrientation(double yaw, double pitch);
  void SetTarget(QVector3D target) { target_ = target; }

  QVector3D Eye() const;
  QVector3D Forward() const;  // from the eye towards the target, unit
  QVector3D Right() const;
  QVector3D Up() const;
  QMatrix4x4 View() const;
  QMatrix4x4 Projection() const;
  QMatrix4x4 ViewProjection() const { return Projection() * View(); }

  // Screen position of a world point; *depth (optional) is its distance along
  // the view direction (negative behind the eye).
  QPointF Project(const QVector3D& world, double* depth = nullptr) const;
  // The ray through a screen point: origin at the eye, unit direction.
  void Ray(QPointF screen, QVector3D* origin, QVector3D* direction) const;
  // Where the ray through `screen` meets the plane through `point` facing the
  // camera.
  QVector3D OnViewPlane(QPointF screen, const QVector3D& point) const;
  // Model units per pixel at `depth` along the view direction.
  double WorldPerPixel(double depth) const;

 private:
  QSize size_{800, 600};
  QVector3D target_{0, 0, 0};
  double distance_ = 5;
  double yaw_ = 0;
  double pitch_ = 0;
  double scene_radius_ = 1;
  double fov_degrees_ = 35;
};

}  // namespace skeletonlab::desktop

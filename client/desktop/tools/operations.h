// The desktop's actions (every operation of SPEC section 3 and the editor's
// own commands) with their menus, shortcuts and tooltips, and the builders
// that turn a selection and a dialog's parameters into the API's commands.
//
// Shortcuts are single keys or one modifier with a key (the paper's users
// disliked cmd+alt+shift combinations). A key may serve node mode and branch
// mode differently (S: slide a joint / resample a branch); only the current
// mode's actions are enabled, so a shortcut is never ambiguous.
#pragma once

#include <QString>
#include <QVector3D>
#include <cstdint>
#include <optional>
#include <vector>

#include "client/desktop/model/document_mirror.h"
#include "skeletonlab/v1/operations.pb.h"

namespace skeletonlab::desktop {

namespace v1 = ::skeletonlab::v1;

enum class ActionScope { kAlways, kNodeMode, kBranchMode };

struct ActionSpec {
  const char* id;        // "remove", "view.front"; operations use their SPEC name
  const char* label;     // menu text
  const char* menu;      // "File", "Edit", "Select", "View", "Node", "Branch", "Skeleton"
  const char* shortcut;  // QKeySequence text, "" for none
  const char* tip;       // one sentence for the tooltip and status bar
  ActionScope scope;
  bool toolbar;  // shown on the toolbar
  bool checkable;
};

// Every action, in menu order.
const std::vector<ActionSpec>& ActionCatalog();
// nullptr for an unknown id.
const ActionSpec* FindAction(const char* id);
// "Remove (Del): ..." as the tooltip shows it.
QString ActionTooltip(const ActionSpec& spec);

// Command builders. Rotations take an axis (need not be unit) and an angle in
// degrees, as the dialogs ask for them; the API wants radians.
v1::Rotation AxisAngle(QVector3D axis, double degrees);
v1::Vec3 Vec(QVector3D v);
v1::Link ToLink(LinkPair l);

v1::Command AddNode(std::optional<std::uint64_t> anchor, QVector3D position,
                    std::optional<double> radius);
v1::Command Move(const std::vector<std::uint64_t>& nodes, QVector3D translation, bool keep_inside);
v1::Command Transform(const std::vector<std::uint64_t>& nodes, QVector3D axis, double degrees,
                      std::optional<QVector3D> pivot, QVector3D translation);
v1::Command SetRadius(const std::vector<std::uint64_t>& nodes, v1::SetRadiusOp::Mode mode,
                      double value);
v1::Command Midpoint(std::uint64_t a, std::uint64_t b);
v1::Command Slide(std::uint64_t node, double t);
v1::Command Remove(const std::vector<std::uint64_t>& nodes,
                   std::optional<std::uint64_t> transfer_to);
v1::Command Copy(const std::vector<std::uint64_t>& nodes, std::uint64_t source);
v1::Command Paste(std::uint64_t destination, std::optional<std::pair<QVector3D, double>> rotation);
v1::Command Merge(std::uint64_t a, std::uint64_t b, bool keep_a);
v1::Command Link(std::uint64_t a, std::uint64_t b);
v1::Command Unlink(std::uint64_t a, std::uint64_t b);
v1::Command Articulation(const std::vector<std::uint64_t>& nodes, bool on);
v1::Command Prune(LinkPair branch);
v1::Command RemoveBranch(LinkPair branch, v1::RemoveBranchOp::InternalPolicy policy);
// Empty `branches`: every branch.
v1::Command RemoveSpurious(const std::vector<LinkPair>& branches, std::optional<double> scale);

struct ResampleParams {
  enum class Target { kCount, kSpacing, kPercentage } target = Target::kCount;
  double value = 8;
  bool smooth_curve = false;
};
v1::Command Resample(const std::vector<LinkPair>& branches, const ResampleParams& p);

struct ApproximateParams {
  bool radius_distance = false;     // else Douglas-Peucker
  std::optional<double> tolerance;  // Douglas-Peucker, model units (unset: relative default)
  std::optional<double> scale;      // radius distance (unset: default)
};
v1::Command Approximate(const std::vector<LinkPair>& branches, const ApproximateParams& p);

struct SmoothParams {
  std::optional<std::uint32_t> iterations;
  std::optional<double> strength;
  bool radii = false;
};
v1::Command Smooth(const std::vector<LinkPair>& branches, const SmoothParams& p);
v1::Command CleanupClusters(std::optional<double> scale);
v1::Command FixExternal(std::optional<double> epsilon);

struct RecenterParams {
  v1::RecenterOp::Method method = v1::RecenterOp::ITERATIVE;
  std::vector<std::uint64_t> nodes;  // empty: all
  std::optional<std::uint32_t> rays, iterations;
  std::optional<double> z_score_limit;
  bool update_radii = true;
  bool protect_branching_zones = false;
};
v1::Command Recenter(const RecenterParams& p);
v1::Command EstimateRadii(const std::vector<std::uint64_t>& nodes);
v1::Command Pose(std::uint64_t node, QVector3D axis, double degrees);
v1::Command TransformAll(QVector3D axis, double degrees, QVector3D translation, double scale,
                         std::optional<QVector3D> pivot);
v1::Command AlignToMesh();

}  // namespace skeletonlab::desktop

#include "client/desktop/tools/operations.h"

#include <QKeySequence>
#include <cmath>
#include <cstring>

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
using S = ActionScope;
}  // namespace

const std::vector<ActionSpec>& ActionCatalog() {
  static const std::vector<ActionSpec> kActions = {
      // File.
      {"file.connect", "Connect to server...", "File", "",
       "Choose the server, your user name or token", S::kAlways, false, false},
      {"file.open", "Open document...", "File", "Ctrl+O", "Open a document stored on the server",
       S::kAlways, true, false},
      {"file.import", "Import skeleton...", "File", "Ctrl+I",
       "Import a skeleton file (.skel, .cg, .cgr, .cskel, polylines, SWC, OBJ, JSON) as a new "
       "document",
       S::kAlways, true, false},
      {"file.export", "Export...", "File", "Ctrl+E", "Export the document to a file", S::kAlways,
       false, false},
      {"file.attach_mesh", "Attach mesh...", "File", "Ctrl+U",
       "Upload a mesh (OFF, OBJ, PLY, STL) and attach it to the document", S::kAlways, false,
       false},
      {"file.extract", "New from mesh (extract)...", "File", "Ctrl+N",
       "Extract a skeleton from a mesh by mean-curvature flow into a new document", S::kAlways,
       false, false},
      {"file.picture", "Save picture...", "File", "Ctrl+P", "Save the view as a PNG picture",
       S::kAlways, false, false},
      {"file.quit", "Quit", "File", "Ctrl+Q", "Close the editor", S::kAlways, false, false},
      // Edit.
      {"edit.undo", "Undo", "Edit", "Ctrl+Z",
       "Undo your latest step in this document (on the server)", S::kAlways, true, false},
      {"edit.redo", "Redo", "Edit", "Ctrl+Y", "Redo the step you undid last", S::kAlways, true,
       false},
      {"edit.undo_selection", "Undo selection", "Edit", "Shift+Z",
       "Go back to your previous selection", S::kAlways, false, false},
      {"edit.redo_selection", "Redo selection", "Edit", "Shift+Y",
       "Redo a selection change you undid", S::kAlways, false, false},
      {"copy", "Copy", "Edit", "Ctrl+C",
       "Copy the selected (connected) nodes to your clipboard, with a source node", S::kNodeMode,
       false, false},
      {"paste", "Paste", "Edit", "Ctrl+V",
       "Paste your clipboard onto the selected node (the copy's source lands on it)", S::kNodeMode,
       false, false},
      {"paste.rotated", "Paste rotated...", "Edit", "Alt+V",
       "Paste with a rotation about the destination", S::kNodeMode, false, false},
      {"comment.add", "Add comment...", "Edit", "Shift+C",
       "Leave a review comment on the selected node or branch, or on the document", S::kAlways,
       false, false},
      // Select.
      {"select.all", "Select all", "Select", "Ctrl+A",
       "Select every node (every branch in branch mode)", S::kAlways, false, false},
      {"select.none", "Select none", "Select", "Esc",
       "Clear the selection (or leave add-node and pick modes)", S::kAlways, false, false},
      {"select.leaves", "Select leaves", "Select", "", "Select every leaf", S::kAlways, false,
       false},
      {"select.branching", "Select branching nodes", "Select", "", "Select every branching node",
       S::kAlways, false, false},
      {"select.articulations", "Select articulations", "Select", "", "Select every articulation",
       S::kAlways, false, false},
      // View.
      {"mode.node", "Node mode", "View", "N", "Operations on selected nodes", S::kAlways, true,
       true},
      {"mode.branch", "Branch mode", "View", "B", "Operations on selected branches", S::kAlways,
       true, true},
      {"mode.toggle", "Switch mode", "View", "Tab", "Switch between node and branch mode",
       S::kAlways, false, false},
      {"handle.none", "Select tool", "View", "Q", "Click and rubber band select; no handle",
       S::kAlways, true, true},
      {"handle.move", "Move handle", "View", "W",
       "Drag the arrows to move the selection (one undo step per drag)", S::kAlways, true, true},
      {"handle.rotate", "Rotate handle", "View", "E",
       "Drag the rings to rotate the selection about its centre", S::kAlways, true, true},
      {"view.front", "Front view", "View", "1", "Look from the front (+z)", S::kAlways, true,
       false},
      {"view.side", "Side view", "View", "2", "Look from the side (+x)", S::kAlways, true, false},
      {"view.top", "Top view", "View", "3", "Look from the top (+y)", S::kAlways, true, false},
      {"view.fit", "Fit", "View", "F", "Show the whole document", S::kAlways, true, false},
      {"view.balls", "Show balls", "View", "O", "Show each node's ball (its radius), translucent",
       S::kAlways, true, true},
      {"view.mesh", "Show mesh", "View", "H", "Show the document's mesh", S::kAlways, true, true},
      {"view.wireframe", "Mesh as wireframe", "View", "Shift+H",
       "Draw the mesh as a wireframe instead of a shaded surface", S::kAlways, false, true},
      // Node mode (SPEC 3.1).
      {"add-node", "Add node", "Node", "A",
       "Click in the view to add nodes linked to the selected node", S::kNodeMode, true, true},
      {"remove", "Remove", "Node", "Del",
       "Remove the selected nodes (a branching node asks how to handle its links)", S::kNodeMode,
       true, false},
      {"midpoint", "Midpoint", "Node", "I",
       "Insert a node halfway between two selected linked nodes", S::kNodeMode, true, false},
      {"slide", "Slide...", "Node", "S",
       "Slide the selected joint along the segment between its neighbours", S::kNodeMode, true,
       false},
      {"link", "Link", "Node", "L", "Link the two selected nodes", S::kNodeMode, true, false},
      {"unlink", "Unlink", "Node", "U", "Remove the link between the two selected nodes",
       S::kNodeMode, true, false},
      {"merge", "Merge...", "Node", "M", "Merge two selected nodes into one", S::kNodeMode, true,
       false},
      {"articulation", "Articulation", "Node", "J",
       "Mark the selected joints as articulations (or unmark them)", S::kNodeMode, true, false},
      {"set-radius", "Set radius...", "Node", "R",
       "Set, scale or add to the radius of the selected nodes", S::kNodeMode, true, false},
      {"radius.grow", "Grow radius", "Node", "]", "Scale the selected nodes' radii by 1.1",
       S::kNodeMode, false, false},
      {"radius.shrink", "Shrink radius", "Node", "[", "Scale the selected nodes' radii by 1/1.1",
       S::kNodeMode, false, false},
      {"move", "Move by...", "Node", "G", "Translate the selected nodes by an exact amount",
       S::kNodeMode, false, false},
      {"transform", "Transform...", "Node", "T",
       "Rotate (and translate) the selected nodes about a pivot", S::kNodeMode, false, false},
      // Branch mode (SPEC 3.2).
      {"prune", "Prune", "Branch", "P", "Remove the leaf of each selected leaf-ending branch",
       S::kBranchMode, true, false},
      {"remove-branch", "Remove branch", "Branch", "Del",
       "Remove the selected branches (internal ones ask where their ends merge)", S::kBranchMode,
       true, false},
      {"remove-spurious", "Remove spurious...", "Branch", "X",
       "Remove branches whose end balls intersect (selected branches, or all)", S::kBranchMode,
       true, false},
      {"resample", "Resample...", "Branch", "S",
       "Give the selected branches a new number of nodes (arc length)", S::kBranchMode, true,
       false},
      {"approximate", "Approximate...", "Branch", "D",
       "Keep a subset of each selected branch's nodes (Douglas-Peucker or radius distance)",
       S::kBranchMode, true, false},
      {"smooth", "Smooth...", "Branch", "Shift+S",
       "Laplacian smoothing of the selected branches' joints", S::kBranchMode, true, false},
      {"cleanup-clusters", "Clean up clusters...", "Branch", "C",
       "Thin the clusters of nodes crowded around branching nodes", S::kBranchMode, false, false},
      // Skeleton-wide (SPEC 3.3, 3.4).
      {"fix-external", "Fix external nodes...", "Skeleton", "Alt+F",
       "Move every node outside the mesh inside it", S::kAlways, true, false},
      {"recenter", "Recenter...", "Skeleton", "Alt+R",
       "Recenter nodes in the mesh (iterative, ellipse fit, SQEM, cutting plane)", S::kAlways, true,
       false},
      {"estimate-radii", "Estimate radii", "Skeleton", "Alt+E",
       "Radius = distance to the surface, for the selected nodes or all", S::kAlways, false, false},
      {"pose", "Pose...", "Skeleton", "Alt+P",
       "Rotate a limb rigidly about its nearest articulation (select an articulation or a leaf)",
       S::kNodeMode, false, false},
      {"transform-all", "Transform all...", "Skeleton", "Alt+T",
       "Rotate, scale and translate the whole skeleton (align it to the mesh)", S::kAlways, false,
       false},
      {"align-to-mesh", "Align to mesh", "Skeleton", "Alt+A",
       "Match the skeleton's centroid, axes and extent to the mesh (a starting point)", S::kAlways,
       false, false},
      {"check", "Check...", "Skeleton", "Alt+C",
       "Quality report: kinds, branches, components, nodes outside, spurious candidates",
       S::kAlways, true, false},
      // Help.
      {"help.shortcuts", "Shortcuts", "Help", "F1", "The table of shortcuts and mouse gestures",
       S::kAlways, false, false},
  };
  return kActions;
}

const ActionSpec* FindAction(const char* id) {
  for (const ActionSpec& a : ActionCatalog())
    if (std::strcmp(a.id, id) == 0) return &a;
  return nullptr;
}

QString ActionTooltip(const ActionSpec& spec) {
  QString label = QString::fromUtf8(spec.label);
  label.remove(QStringLiteral("..."));
  QString key = QKeySequence(QString::fromUtf8(spec.shortcut)).toString(QKeySequence::NativeText);
  QString head = key.isEmpty() ? label : QStringLiteral("%1 (%2)").arg(label, key);
  return QStringLiteral("%1: %2").arg(head, QString::fromUtf8(spec.tip));
}

v1::Vec3 Vec(QVector3D v) {
  v1::Vec3 out;
  out.set_x(v.x());
  out.set_y(v.y());
  out.set_z(v.z());
  return out;
}

v1::Link ToLink(LinkPair l) {
  v1::Link out;
  out.set_a(std::min(l.first, l.second));
  out.set_b(std::max(l.first, l.second));
  return out;
}

v1::Rotation AxisAngle(QVector3D axis, double degrees) {
  v1::Rotation r;
  *r.mutable_axis_angle()->mutable_axis() = Vec(axis);
  r.mutable_axis_angle()->set_angle(degrees * kPi / 180.0);
  return r;
}

namespace {
template <typename Op>
void AddNodes(Op* op, const std::vector<std::uint64_t>& nodes) {
  for (std::uint64_t n : nodes) op->add_nodes(n);
}
template <typename Op>
void AddBranches(Op* op, const std::vector<LinkPair>& branches) {
  for (const LinkPair& l : branches) *op->add_branches() = ToLink(l);
}
}  // namespace

v1::Command AddNode(std::optional<std::uint64_t> anchor, QVector3D position,
                    std::optional<double> radius) {
  v1::Command c;
  auto* op = c.mutable_add_node();
  if (anchor) op->set_anchor(*anchor);
  *op->mutable_position() = Vec(position);
  if (radius) op->set_radius(*radius);
  return c;
}

v1::Command Move(const std::vector<std::uint64_t>& nodes, QVector3D translation, bool keep_inside) {
  v1::Command c;
  auto* op = c.mutable_move();
  AddNodes(op, nodes);
  *op->mutable_translation() = Vec(translation);
  op->set_keep_inside(keep_inside);
  return c;
}

v1::Command Transform(const std::vector<std::uint64_t>& nodes, QVector3D axis, double degrees,
                      std::optional<QVector3D> pivot, QVector3D translation) {
  v1::Command c;
  auto* op = c.mutable_transform();
  AddNodes(op, nodes);
  *op->mutable_rotation() = AxisAngle(axis, degrees);
  if (pivot) *op->mutable_pivot() = Vec(*pivot);
  *op->mutable_translation() = Vec(translation);
  return c;
}

v1::Command SetRadius(const std::vector<std::uint64_t>& nodes, v1::SetRadiusOp::Mode mode,
                      double value) {
  v1::Command c;
  auto* op = c.mutable_set_radius();
  AddNodes(op, nodes);
  op->set_mode(mode);
  op->set_value(value);
  return c;
}

v1::Command Midpoint(std::uint64_t a, std::uint64_t b) {
  v1::Command c;
  c.mutable_midpoint()->set_a(a);
  c.mutable_midpoint()->set_b(b);
  return c;
}

v1::Command Slide(std::uint64_t node, double t) {
  v1::Command c;
  c.mutable_slide()->set_node(node);
  c.mutable_slide()->set_t(t);
  return c;
}

v1::Command Remove(const std::vector<std::uint64_t>& nodes,
                   std::optional<std::uint64_t> transfer_to) {
  v1::Command c;
  auto* op = c.mutable_remove();
  AddNodes(op, nodes);
  if (transfer_to) {
    op->set_policy(v1::RemoveOp::TRANSFER);
    op->set_transfer_to(*transfer_to);
  } else {
    op->set_policy(v1::RemoveOp::DETACH);
  }
  return c;
}

v1::Command Copy(const std::vector<std::uint64_t>& nodes, std::uint64_t source) {
  v1::Command c;
  AddNodes(c.mutable_copy(), nodes);
  c.mutable_copy()->set_source(source);
  return c;
}

v1::Command Paste(std::uint64_t destination, std::optional<std::pair<QVector3D, double>> rotation) {
  v1::Command c;
  c.mutable_paste()->set_destination(destination);
  if (rotation)
    *c.mutable_paste()->mutable_rotation() = AxisAngle(rotation->first, rotation->second);
  return c;
}

v1::Command Merge(std::uint64_t a, std::uint64_t b, bool keep_a) {
  v1::Command c;
  c.mutable_merge()->set_a(a);
  c.mutable_merge()->set_b(b);
  c.mutable_merge()->set_position(keep_a ? v1::MergeOp::KEEP_A : v1::MergeOp::MIDPOINT);
  return c;
}

v1::Command Link(std::uint64_t a, std::uint64_t b) {
  v1::Command c;
  c.mutable_link()->set_a(a);
  c.mutable_link()->set_b(b);
  return c;
}

v1::Command Unlink(std::uint64_t a, std::uint64_t b) {
  v1::Command c;
  c.mutable_unlink()->set_a(a);
  c.mutable_unlink()->set_b(b);
  return c;
}

v1::Command Articulation(const std::vector<std::uint64_t>& nodes, bool on) {
  v1::Command c;
  AddNodes(c.mutable_articulation(), nodes);
  c.mutable_articulation()->set_on(on);
  return c;
}

v1::Command Prune(LinkPair branch) {
  v1::Command c;
  *c.mutable_prune()->mutable_branch() = ToLink(branch);
  return c;
}

v1::Command RemoveBranch(LinkPair branch, v1::RemoveBranchOp::InternalPolicy policy) {
  v1::Command c;
  *c.mutable_remove_branch()->mutable_branch() = ToLink(branch);
  c.mutable_remove_branch()->set_policy(policy);
  return c;
}

v1::Command RemoveSpurious(const std::vector<LinkPair>& branches, std::optional<double> scale) {
  v1::Command c;
  AddBranches(c.mutable_remove_spurious(), branches);
  if (scale) c.mutable_remove_spurious()->set_scale(*scale);
  return c;
}

v1::Command Resample(const std::vector<LinkPair>& branches, const ResampleParams& p) {
  v1::Command c;
  auto* op = c.mutable_resample();
  AddBranches(op, branches);
  op->set_all(branches.empty());
  switch (p.target) {
    case ResampleParams::Target::kCount:
      op->set_count(static_cast<std::uint32_t>(std::max(0.0, std::round(p.value))));
      break;
    case ResampleParams::Target::kSpacing:
      op->set_spacing(p.value);
      break;
    case ResampleParams::Target::kPercentage:
      op->set_percentage(p.value);
      break;
  }
  op->set_smooth_curve(p.smooth_curve);
  return c;
}

v1::Command Approximate(const std::vector<LinkPair>& branches, const ApproximateParams& p) {
  v1::Command c;
  auto* op = c.mutable_approximate();
  AddBranches(op, branches);
  op->set_all(branches.empty());
  op->set_method(p.radius_distance ? v1::ApproximateOp::RADIUS_DISTANCE
                                   : v1::ApproximateOp::DOUGLAS_PEUCKER);
  if (p.tolerance) op->set_tolerance(*p.tolerance);
  if (p.scale) op->set_scale(*p.scale);
  return c;
}

v1::Command Smooth(const std::vector<LinkPair>& branches, const SmoothParams& p) {
  v1::Command c;
  auto* op = c.mutable_smooth();
  AddBranches(op, branches);
  if (p.iterations) op->set_iterations(*p.iterations);
  if (p.strength) op->set_strength(*p.strength);
  op->set_radii(p.radii);
  return c;
}

v1::Command CleanupClusters(std::optional<double> scale) {
  v1::Command c;
  auto* op = c.mutable_cleanup_clusters();
  if (scale) op->set_scale(*scale);
  return c;
}

v1::Command FixExternal(std::optional<double> epsilon) {
  v1::Command c;
  auto* op = c.mutable_fix_external();
  if (epsilon) op->set_epsilon(*epsilon);
  return c;
}

v1::Command Recenter(const RecenterParams& p) {
  v1::Command c;
  auto* op = c.mutable_recenter();
  op->set_method(p.method);
  AddNodes(op, p.nodes);
  if (p.rays) op->set_rays(*p.rays);
  if (p.iterations) op->set_iterations(*p.iterations);
  if (p.z_score_limit) op->set_z_score_limit(*p.z_score_limit);
  op->set_update_radii(p.update_radii);
  op->set_protect_branching_zones(p.protect_branching_zones);
  return c;
}

v1::Command EstimateRadii(const std::vector<std::uint64_t>& nodes) {
  v1::Command c;
  AddNodes(c.mutable_estimate_radii(), nodes);
  return c;
}

v1::Command Pose(std::uint64_t node, QVector3D axis, double degrees) {
  v1::Command c;
  c.mutable_pose()->set_node(node);
  *c.mutable_pose()->mutable_rotation() = AxisAngle(axis, degrees);
  return c;
}

v1::Command TransformAll(QVector3D axis, double degrees, QVector3D translation, double scale,
                         std::optional<QVector3D> pivot) {
  v1::Command c;
  auto* op = c.mutable_transform_all();
  *op->mutable_rotation() = AxisAngle(axis, degrees);
  *op->mutable_translation() = Vec(translation);
  op->set_scale(scale);
  if (pivot) *op->mutable_pivot() = Vec(*pivot);
  return c;
}

v1::Command AlignToMesh() {
  v1::Command c;
  c.mutable_align_to_mesh();
  return c;
}

}  // namespace skeletonlab::desktop

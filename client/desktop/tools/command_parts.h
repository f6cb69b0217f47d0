// The parts of the API's commands that the desktop fills from Qt values: the
// builders the action files (tools/actions/) and the drag stream share.
// Each action sets its operation's own fields on the generated message.
//
//   v1::Command c;
//   auto* op = c.mutable_move();
//   AddNodes(op, nodes);
//   *op->mutable_translation() = Vec(step);
#pragma once

#include <QQuaternion>
#include <QString>
#include <QVector3D>
#include <cstdint>
#include <optional>
#include <vector>

#include "client/desktop/model/document_mirror.h"
#include "skeletonlab/v1/operations.pb.h"

namespace skeletonlab::desktop {

namespace v1 = ::skeletonlab::v1;

v1::Vec3 Vec(QVector3D v);
// The link in the API's order (a < b).
v1::Link ToLink(LinkPair l);
// A rotation from an axis (need not be unit) and an angle in degrees, as the
// dialogs ask for them; the API wants radians.
v1::Rotation AxisAngle(QVector3D axis, double degrees);
// A rotation from a quaternion (the rotate handle's).
v1::Rotation Rotation(QQuaternion q);

// A list of node types as a user types it: comma-separated numbers or the
// names of the API's NodeType, in any case, with spaces, dashes or
// underscores ("1, axon", "Basal dendrite", "end-point"); repeats count once.
// nullopt for an item that is neither (`*error` says which), or for a list
// without any item.
std::optional<std::vector<std::uint32_t>> ParseTypeList(const QString& text,
                                                        QString* error = nullptr);

// Appends to an operation's `nodes` or `branches`.
template <typename Op>
void AddNodes(Op* op, const std::vector<std::uint64_t>& nodes) {
  for (std::uint64_t n : nodes) op->add_nodes(n);
}
template <typename Op>
void AddBranches(Op* op, const std::vector<LinkPair>& branches) {
  for (const LinkPair& l : branches) *op->add_branches() = ToLink(l);
}

}  // namespace skeletonlab::desktop

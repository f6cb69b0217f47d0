// Picking in screen space: the node or link under the cursor and the nodes
// inside a rubber band, given the camera and the mirror. Every function is
// one pass over the nodes (or links): O(n), about a millisecond for 100 000
// nodes, and only on clicks.
#pragma once

#include <QPointF>
#include <QRectF>
#include <optional>
#include <vector>

#include "client/desktop/model/document_mirror.h"
#include "client/desktop/view/camera.h"

namespace skeletonlab::desktop {

// The node drawn nearest to `screen` within `tolerance` pixels; among nodes
// at about the same screen distance, the one nearest to the eye.
std::optional<std::uint64_t> PickNode(const DocumentMirror& mirror, const Camera& camera,
                                      QPointF screen, double tolerance);
// The link whose drawn segment passes nearest to `screen` within `tolerance`.
std::optional<LinkPair> PickLink(const DocumentMirror& mirror, const Camera& camera, QPointF screen,
                                 double tolerance);
// Nodes in front of the eye whose drawn position is inside `rect`.
std::vector<std::uint64_t> NodesInRect(const DocumentMirror& mirror, const Camera& camera,
                                       const QRectF& rect);
// One link per branch that has a link with both ends inside `rect`.
std::vector<LinkPair> BranchesInRect(const DocumentMirror& mirror, const Camera& camera,
                                     const QRectF& rect);

}  // namespace skeletonlab::desktop

// Toolbar and menu icons, drawn with QPainter (no icon theme needed): small
// skeleton glyphs in the node-kind colours with a symbol for the operation.
#pragma once

#include <QIcon>
#include <QString>

namespace skeletonlab::desktop {

// The icon of an action id of tools/operations.h; a plain dot for ids
// without a drawing of their own.
QIcon ActionIcon(const QString& id);

}  // namespace skeletonlab::desktop

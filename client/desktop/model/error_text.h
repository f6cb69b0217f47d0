// Readable messages for the server's refusals: the reason token of the
// status details becomes a sentence a user understands ("Removing node 12
// would split the skeleton in two; transfer its links to a neighbour
// instead."), followed by the nodes concerned and, for undo and redo
// conflicts, who changed each of them since and at which revision. Unknown
// reasons fall back to the server's own message. The code name is kept at the
// end for bug reports.
#pragma once

#include <QString>

#include "client/cpp/result.h"

namespace skeletonlab::desktop {

// `action` is what the user tried ("Remove", "Undo"); it starts the message.
// A count with its noun: "1 node", "3 nodes".
QString Counted(qulonglong n, const char* one, const char* many);

QString ReadableError(const client::Error& error, const QString& action);

}  // namespace skeletonlab::desktop

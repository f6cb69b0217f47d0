// Binding of API commands to core operations: the one dispatch from the
// Command oneof to the operation functions (docs/architecture.md, "Adding an
// operation": adding an operation adds one case here, or in BindMeshCommand,
// mesh_commands.h, for an operation that needs the mesh).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "skeletonlab/doc/batch.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/status.h"
#include "skeletonlab/v1/operations.pb.h"

namespace skeletonlab::server {

// What commands may use besides the skeleton.
struct CommandEnv {
  // The document's mesh, nullptr when none is attached.
  const SurfaceQuery* surface = nullptr;
  // The caller's clipboard (for paste), nullptr when empty.
  std::shared_ptr<const ops::Clipboard> clipboard;
};

struct BoundCommand {
  std::string op;    // the operation's name ("remove-spurious")
  BatchCommand run;  // computes the operation's result against a skeleton
  bool long_running = false;  // see IsLongRunning
};

// Whether the operation's cost grows with the whole document (or a whole
// selection of it) rather than with the nodes the command names: such
// commands run off the callers' threads and on a working copy in a batch.
bool IsLongRunning(const ::skeletonlab::v1::Command& command);

// Converts one command's parameters (INVALID_ARGUMENT for malformed ones, e.g.
// no operation set, a self-link as a branch) and binds the operation. A `copy`
// stores what it copied in *copied when it runs. Mesh operations without a mesh
// fail when run with FAILED_PRECONDITION (NO_MESH).
StatusOr<BoundCommand> BindCommand(const ::skeletonlab::v1::Command& command,
                                   const CommandEnv& env,
                                   std::shared_ptr<std::optional<ops::Clipboard>> copied);

// The kebab-case name of a command's operation ("" when none is set).
std::string OpName(const ::skeletonlab::v1::Command& command);

}  // namespace skeletonlab::server

#include "skeletonlab/doc/batch.h"

#include <exception>
#include <string>
#include <utility>

#include "skeletonlab/interrupt.h"

namespace skeletonlab {

StatusOr<OpResult> RunCommand(const BatchCommand& command, const Skeleton& s) {
  if (!command) return Status::InvalidArgument("empty command").WithReason("EMPTY_COMMAND");
  try {
    StatusOr<OpResult> r = command(s);
    // Ids are the one resource an edit consumes from the document itself:
    // running out is a refusal of the command, never a wrapped id.
    if (r.ok()) SKL_RETURN_IF_ERROR(CheckIdRoom(r->edit));
    // A locked node keeps its place whatever the command (edit.h, CheckLocks).
    if (r.ok()) SKL_RETURN_IF_ERROR(CheckLocks(r->edit));
    return r;
  } catch (const Interrupted& i) {
    return i.status;  // cancelled, past its deadline, shutting down, over budget
  } catch (const std::exception& e) {
    return Status::Internal(std::string("command threw: ") + e.what());
  } catch (...) {
    return Status::Internal("command threw a non-standard exception");
  }
}

Status CommandError(std::size_t index, std::size_t count, const Status& error) {
  if (count <= 1) return error;
  Status out(error.code(), "command " + std::to_string(index + 1) + " of " +
                               std::to_string(count) + ": " + error.message());
  out.WithReason(error.reason()).WithNodes(error.nodes());
  return std::move(out).WithLine(error.line());
}

StatusOr<BatchResult> RunBatch(Skeleton* working, std::span<const BatchCommand> commands) {
  SKL_CHECK(working != nullptr);
  if (commands.empty())
    return Status::InvalidArgument("a batch needs at least one command").WithReason("EMPTY_BATCH");
  std::vector<Edit> applied;
  applied.reserve(commands.size());
  BatchResult result;
  result.reports.reserve(commands.size());
  auto rollback = [&] {
    for (std::size_t i = applied.size(); i-- > 0;)
      SKL_CHECK(Apply(Inverse(applied[i]), working).ok());
  };
  for (std::size_t i = 0; i < commands.size(); ++i) {
    StatusOr<OpResult> r = RunCommand(commands[i], *working);
    Status st = r.ok() ? Apply(r->edit, working) : r.status();
    if (!st.ok()) {
      rollback();
      return CommandError(i, commands.size(), st);
    }
    applied.push_back(std::move(r->edit));
    result.reports.push_back(std::move(r->report));
  }
  // Compose as a balanced tree: each edit takes part in O(log k) compositions.
  while (applied.size() > 1) {
    std::vector<Edit> next;
    next.reserve((applied.size() + 1) / 2);
    for (std::size_t i = 0; i + 1 < applied.size(); i += 2)
      next.push_back(Compose(applied[i], applied[i + 1]));
    if (applied.size() % 2 == 1) next.push_back(std::move(applied.back()));
    applied = std::move(next);
  }
  result.edit = std::move(applied.front());
  return result;
}

}  // namespace skeletonlab

// Whole-file text reading and writing for the skeleton formats.
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/status.h"

namespace skeletonlab {

// The bytes of the file at `path`. NOT_FOUND when it does not exist,
// INVALID_ARGUMENT when it is a directory, PERMISSION_DENIED when it cannot be
// opened, DATA_LOSS on a read error. An empty file is returned as "" (the
// readers refuse it with INVALID_ARGUMENT).
StatusOr<std::string> ReadTextFile(const std::string& path);

// Writes `content` to `path` atomically: a temporary file beside it, flushed,
// then renamed over `path`, so a crash never leaves a half-written file.
// NOT_FOUND when the directory does not exist, PERMISSION_DENIED when it cannot
// be written, DATA_LOSS on a write error.
Status WriteTextFile(const std::string& path, std::string_view content);

}  // namespace skeletonlab

// Node lists as the command line writes them: ids and inclusive ranges,
// separated by commas or spaces ("3,10-20 42"). Used by --focus.
#pragma once

#include <QString>
#include <cstdint>
#include <optional>
#include <vector>

namespace skeletonlab::desktop {

// At most this many ids in one list (ranges included).
inline constexpr std::size_t kMaxListedNodes = 10'000'000;

// The ids in the order written, repeats removed. nullopt with *error
// (optional) for an empty or malformed list, a range whose end is below its
// start, or more than kMaxListedNodes ids.
std::optional<std::vector<std::uint64_t>> ParseNodeList(const QString& text,
                                                        QString* error = nullptr);

}  // namespace skeletonlab::desktop

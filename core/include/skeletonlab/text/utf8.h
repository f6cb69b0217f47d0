// UTF-8 checks for text that crosses a boundary: a file being imported, a
// request, a row read back from the store.
//
// Every piece of text the API carries is a protobuf `string`, which must be
// valid UTF-8: one document name that is not makes every reply that lists it
// fail to serialize, for every client. So text is checked where it enters
// (IsValidUtf8, refused with INVALID_ARGUMENT, reason BAD_UTF8), and text that
// an older store already holds is shown with its invalid bytes escaped
// (EscapeInvalidUtf8) wherever it goes into a reply.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace skeletonlab {

// True when `text` is well-formed UTF-8 (RFC 3629): every sequence complete,
// no overlong forms, no surrogates (U+D800..U+DFFF), nothing above U+10FFFF.
// NUL is a valid character. O(size).
bool IsValidUtf8(std::string_view text);

// The byte offset of the first byte that does not begin a well-formed
// sequence, or std::string_view::npos when `text` is valid UTF-8.
std::size_t FindInvalidUtf8(std::string_view text);

// `text` with every byte that is not part of a well-formed sequence written as
// `\xNN` (two upper-case hex digits); well-formed sequences, backslashes
// included, are kept as they are, so valid text comes back unchanged. The
// result is always valid UTF-8.
std::string EscapeInvalidUtf8(std::string_view text);

}  // namespace skeletonlab

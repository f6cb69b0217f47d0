// A small, fast JSON pull reader and the writing helpers of the native format.
// Internal to the io library: core has no JSON dependency.
//
// The reader walks the text without building a tree: the caller asks for the
// value it expects (object member by member, array element by element), and
// skips what it does not know. Numbers go through std::from_chars (exact),
// strings are unescaped (\uXXXX and surrogate pairs to UTF-8). Errors are
// INVALID_ARGUMENT with the 1-based line. Nesting deeper than kMaxDepth is
// refused, so hostile input cannot exhaust the stack.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/status.h"

namespace skeletonlab::io_internal {

class JsonReader {
 public:
  static constexpr int kMaxDepth = 64;

  explicit JsonReader(std::string_view text) : text_(text) {}

  // The line of the next unread character.
  std::int64_t line() const { return line_; }
  // INVALID_ARGUMENT PARSE_ERROR at the current line.
  Status Error(std::string message) const;

  enum class Type { kObject, kArray, kString, kNumber, kBool, kNull, kEnd, kInvalid };
  // The type of the next value (after whitespace), without consuming it.
  Type Peek();

  Status BeginObject();
  // Reads the next member's key (and its ':'), true; false at the closing '}'.
  // The key's view is valid until the next call.
  Status NextMember(bool* has_member, std::string_view* key);
  Status BeginArray();
  // True when another element follows; false at the closing ']'.
  Status NextElement(bool* has_element);

  // The view points into the text when the string has no escapes, else into
  // `storage`.
  Status ReadString(std::string_view* out, std::string* storage);
  Status ReadString(std::string* out);
  Status ReadDouble(double* out);  // finite, else NON_FINITE
  Status ReadUint(std::uint64_t* out);
  Status ReadInt(std::int64_t* out);
  Status ReadBool(bool* out);
  // Consumes `null` when it comes next.
  bool ReadNullIfPresent();
  Status SkipValue();
  // OK when only whitespace is left.
  Status ExpectEnd();

  // Fast paths for the exact text the native writer produces. Each tries to
  // read, at the current position (after whitespace), one canonical value:
  //   {"id":N,"x":X,"y":Y,"z":Z,"r":R,"articulation":B,"type":T,"locked":L}
  //                          (node; articulation, type and locked optional,
  //                          absent ones false / 0; a node with tags is not
  //                          canonical)
  //   [A,B]                  (link)
  // On success the value is consumed and true returned; otherwise nothing is
  // consumed and the caller reads the value with the general calls above (which
  // also produce the errors). Numbers follow JSON's grammar.
  bool TryCanonicalNode(std::uint64_t* id, double xyzr[4], bool* articulation, std::uint32_t* type,
                        bool* locked);
  bool TryCanonicalPair(std::uint64_t* a, std::uint64_t* b);

 private:
  void SkipSpace();
  Status Expect(char c, const char* what);
  Status NumberToken(std::string_view* token);
  Status SkipValueAt(int depth);

  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  // Per open container: whether its first member/element is still to come.
  std::vector<bool> first_;
  std::string key_storage_;
};

// Appends `s` as a JSON string literal (quotes, escapes for '"', '\\' and
// control characters; other bytes as they are).
void AppendJsonString(std::string* out, std::string_view s);

}  // namespace skeletonlab::io_internal

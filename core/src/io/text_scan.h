// Line and token scanning for the text readers, and the shortest round-trip
// number formatting for the writers. Internal to the io library.
//
// Lines end at '\n'; a '\r' before it (or anywhere) is whitespace. Tokens are
// separated by spaces, tabs, '\r', '\v' and '\f'. Numbers go through
// std::from_chars / std::to_chars: no locale, no iostreams, exact round trips.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

#include "skeletonlab/status.h"

namespace skeletonlab::io_internal {

// Reason tokens of INVALID_ARGUMENT import errors.
inline constexpr char kParseError[] = "PARSE_ERROR";
inline constexpr char kNonFinite[] = "NON_FINITE";
inline constexpr char kNegativeRadius[] = "NEGATIVE_RADIUS";
inline constexpr char kCountMismatch[] = "COUNT_MISMATCH";
inline constexpr char kTruncated[] = "TRUNCATED";
inline constexpr char kEmptyFile[] = "EMPTY_FILE";
inline constexpr char kDuplicateId[] = "DUPLICATE_ID";
inline constexpr char kUnknownFormat[] = "UNKNOWN_FORMAT";
inline constexpr char kBadUtf8[] = "BAD_UTF8";
inline constexpr char kBadTag[] = "BAD_TAG";  // graph/annotations.h: ValidateTag
// Reason of the RESOURCE_EXHAUSTED import error for ids past kNodeIdLimit.
inline constexpr char kIdsExhausted[] = "IDS_EXHAUSTED";

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Strips leading and trailing whitespace.
std::string_view Trim(std::string_view s);

// `text` without a leading UTF-8 byte-order mark (files saved by some editors
// start with one; it is not part of any format).
inline std::string_view StripUtf8Bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// True when `text` holds nothing but whitespace and newlines.
bool IsBlank(std::string_view text);

// Iterates over the lines of a text with their 1-based numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // The next line (without its '\n'); false at the end of the text.
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_number_;
    return true;
  }
  // The next line that is not blank; false at the end.
  bool NextNonBlank(std::string_view* line) {
    while (Next(line))
      if (!Trim(*line).empty()) return true;
    return false;
  }
  // The number of the line last returned (0 before the first).
  std::int64_t line_number() const { return line_number_; }
  // The number of the file's last line (where a truncated file ends).
  std::int64_t LastLineNumber() const;

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_number_ = 0;
};

// Whitespace-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}

  bool Next(std::string_view* token) {
    const char* p = line_.data() + pos_;
    const char* e = line_.data() + line_.size();
    while (p < e && IsSpace(*p)) ++p;
    if (p == e) {
      pos_ = line_.size();
      return false;
    }
    const char* b = p;
    while (p < e && !IsSpace(*p)) ++p;
    *token = std::string_view(b, static_cast<std::size_t>(p - b));
    pos_ = static_cast<std::size_t>(p - line_.data());
    return true;
  }
  // True when only whitespace is left.
  bool AtEnd() {
    while (pos_ < line_.size() && IsSpace(line_[pos_])) ++pos_;
    return pos_ >= line_.size();
  }
  // The rest of the line, untouched.
  std::string_view Rest() const { return line_.substr(pos_); }
  // Number of tokens on the whole line.
  static std::size_t Count(std::string_view line);

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
};

enum class NumberResult { kOk, kNotANumber, kOutOfRange };

// A decimal floating-point token (an optional leading '+' is accepted; "nan" and
// "inf" parse and are left for the caller to refuse as non-finite).
inline NumberResult ParseDouble(std::string_view token, double* out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, *out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) return NumberResult::kOutOfRange;
  if (r.ec != std::errc() || r.ptr != e || b == e) return NumberResult::kNotANumber;
  return NumberResult::kOk;
}

// An integer token. Integral floating-point spellings ("3.0", "-1.0e0") are
// accepted too, as some tools write ids that way; "3.5" is not an integer.
NumberResult ParseInt64(std::string_view token, std::int64_t* out);

// `token` quoted for an error message: at most 32 characters, control and
// non-ASCII bytes escaped.
std::string Quote(std::string_view token);

// INVALID_ARGUMENT "line N: <message>" with reason and line.
Status LineError(std::int64_t line, std::string_view reason, std::string message);
// RESOURCE_EXHAUSTED "line N: <message>" (IDS_EXHAUSTED) with the line: a node
// id or next id of the file that leaves no room below kNodeIdLimit.
Status IdsExhaustedError(std::int64_t line, std::string message);
// INVALID_ARGUMENT "line N: <what> is not valid UTF-8 ..." (BAD_UTF8) when
// `text`, text the file gives a document (a name, a comment), is not valid
// UTF-8; `what` names it ("the document name").
Status CheckUtf8(std::string_view text, std::int64_t line, std::string_view what);
// "line N: expected <what>, found '<token>'" (or "... found the end of the line").
Status ExpectedError(std::int64_t line, std::string_view what, std::string_view token,
                     bool at_end = false);
// Reads a finite double, or returns the error naming `what`.
Status ReadFinite(Tokens& tokens, std::int64_t line, std::string_view what, double* out);
// Reads an integer, or returns the error naming `what`.
Status ReadInt(Tokens& tokens, std::int64_t line, std::string_view what, std::int64_t* out);
// Reads an integer >= 0.
Status ReadCount(Tokens& tokens, std::int64_t line, std::string_view what, std::uint64_t* out);
// Reads a finite radius >= 0.
Status ReadRadius(Tokens& tokens, std::int64_t line, double* out);

// INVALID_ARGUMENT EMPTY_FILE when `content` is blank.
Status CheckNotEmpty(std::string_view content, std::string_view format_name);

// Shortest decimal text that reads back to exactly `value` (std::to_chars).
inline void AppendDouble(std::string* out, double value) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), value);
  out->append(buf, r.ptr);
}
inline void AppendUint(std::string* out, std::uint64_t value) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), value);
  out->append(buf, r.ptr);
}
inline void AppendInt(std::string* out, std::int64_t value) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), value);
  out->append(buf, r.ptr);
}

}  // namespace skeletonlab::io_internal

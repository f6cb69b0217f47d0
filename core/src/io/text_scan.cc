#include "io/text_scan.h"

#include <cmath>
#include <cstdio>

#include "skeletonlab/text/utf8.h"

namespace skeletonlab::io_internal {

std::string_view Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && IsSpace(s[b])) ++b;
  while (e > b && IsSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool IsBlank(std::string_view text) {
  for (char c : text)
    if (!IsSpace(c) && c != '\n') return false;
  return true;
}

std::int64_t LineReader::LastLineNumber() const {
  if (text_.empty()) return 1;
  std::int64_t lines = 1;
  for (char c : text_)
    if (c == '\n') ++lines;
  // A final '\n' ends the last line rather than starting a new one.
  if (text_.back() == '\n') --lines;
  return lines;
}

std::size_t Tokens::Count(std::string_view line) {
  Tokens t(line);
  std::string_view tok;
  std::size_t n = 0;
  while (t.Next(&tok)) ++n;
  return n;
}

NumberResult ParseInt64(std::string_view token, std::int64_t* out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return NumberResult::kNotANumber;
  auto r = std::from_chars(b, e, *out);
  if (r.ec == std::errc() && r.ptr == e) return NumberResult::kOk;
  if (r.ec == std::errc::result_out_of_range) return NumberResult::kOutOfRange;
  // "3.0", "1e3": an integral value written as a float.
  double d;
  NumberResult dr = ParseDouble(token, &d);
  if (dr != NumberResult::kOk) return dr;
  if (!std::isfinite(d) || d != std::floor(d)) return NumberResult::kNotANumber;
  if (d < -9.2e18 || d > 9.2e18) return NumberResult::kOutOfRange;
  *out = static_cast<std::int64_t>(d);
  return NumberResult::kOk;
}

std::string Quote(std::string_view token) {
  std::string out = "'";
  std::size_t n = 0;
  for (unsigned char c : token) {
    if (n++ == 32) {
      out += "...";
      break;
    }
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    }
  }
  out += "'";
  return out;
}

Status LineError(std::int64_t line, std::string_view reason, std::string message) {
  return Status::InvalidArgument("line " + std::to_string(line) + ": " + std::move(message))
      .WithReason(std::string(reason))
      .WithLine(line);
}

Status IdsExhaustedError(std::int64_t line, std::string message) {
  return Status::ResourceExhausted("line " + std::to_string(line) + ": " + std::move(message))
      .WithReason(kIdsExhausted)
      .WithLine(line);
}

Status CheckUtf8(std::string_view text, std::int64_t line, std::string_view what) {
  std::size_t bad = FindInvalidUtf8(text);
  if (bad == std::string_view::npos) return Status::Ok();
  static constexpr char kHex[] = "0123456789ABCDEF";
  const auto b = static_cast<unsigned char>(text[bad]);
  return LineError(line, kBadUtf8,
                   std::string(what) + " is not valid UTF-8 (byte " + std::to_string(bad + 1) +
                       " is 0x" + kHex[b >> 4] + kHex[b & 15] + ")");
}

Status ExpectedError(std::int64_t line, std::string_view what, std::string_view token,
                     bool at_end) {
  std::string m = "expected " + std::string(what) + ", found ";
  m += at_end ? std::string("the end of the line") : Quote(token);
  return LineError(line, kParseError, std::move(m));
}

Status ReadFinite(Tokens& tokens, std::int64_t line, std::string_view what, double* out) {
  std::string_view tok;
  if (!tokens.Next(&tok)) return ExpectedError(line, what, {}, true);
  switch (ParseDouble(tok, out)) {
    case NumberResult::kOk:
      if (std::isfinite(*out)) return Status::Ok();
      [[fallthrough]];
    case NumberResult::kOutOfRange:
      return LineError(line, kNonFinite,
                       std::string(what) + " " + Quote(tok) + " is not a finite number");
    case NumberResult::kNotANumber:
      break;
  }
  return ExpectedError(line, what, tok);
}

Status ReadInt(Tokens& tokens, std::int64_t line, std::string_view what, std::int64_t* out) {
  std::string_view tok;
  if (!tokens.Next(&tok)) return ExpectedError(line, what, {}, true);
  switch (ParseInt64(tok, out)) {
    case NumberResult::kOk:
      return Status::Ok();
    case NumberResult::kOutOfRange:
      return LineError(line, kParseError,
                       std::string(what) + " " + Quote(tok) + " is out of range");
    case NumberResult::kNotANumber:
      break;
  }
  return ExpectedError(line, what, tok);
}

Status ReadCount(Tokens& tokens, std::int64_t line, std::string_view what, std::uint64_t* out) {
  std::int64_t v;
  SKL_RETURN_IF_ERROR(ReadInt(tokens, line, what, &v));
  if (v < 0)
    return LineError(line, kParseError,
                     std::string(what) + " must not be negative (found " + std::to_string(v) + ")");
  *out = static_cast<std::uint64_t>(v);
  return Status::Ok();
}

Status ReadRadius(Tokens& tokens, std::int64_t line, double* out) {
  SKL_RETURN_IF_ERROR(ReadFinite(tokens, line, "a radius", out));
  if (*out < 0) {
    std::string m = "negative radius ";
    AppendDouble(&m, *out);
    return LineError(line, kNegativeRadius, std::move(m));
  }
  return Status::Ok();
}

Status CheckNotEmpty(std::string_view content, std::string_view format_name) {
  if (IsBlank(StripUtf8Bom(content)))
    return LineError(1, kEmptyFile, "the " + std::string(format_name) + " file is empty");
  return Status::Ok();
}

}  // namespace skeletonlab::io_internal

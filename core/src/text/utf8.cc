#include "skeletonlab/text/utf8.h"

#include <cstdint>

namespace skeletonlab {
namespace {

// The length (1 to 4) of the well-formed sequence that starts at p[0], or 0
// when the bytes there are not one. `n` bytes are readable. The ranges are
// those of the Unicode Standard's table of well-formed UTF-8 byte sequences:
// the second byte's range excludes overlong forms (E0, F0), surrogates (ED)
// and code points above U+10FFFF (F4).
std::size_t SequenceLength(const unsigned char* p, std::size_t n) {
  const unsigned char b0 = p[0];
  if (b0 < 0x80) return 1;
  auto in = [](unsigned char b, unsigned char lo, unsigned char hi) { return b >= lo && b <= hi; };
  std::size_t len;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (in(b0, 0xC2, 0xDF)) {
    len = 2;
  } else if (in(b0, 0xE0, 0xEF)) {
    len = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (in(b0, 0xF0, 0xF4)) {
    len = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;  // a continuation byte, C0/C1 (always overlong) or F5..FF
  }
  if (n < len || !in(p[1], lo, hi)) return 0;
  for (std::size_t i = 2; i < len; ++i)
    if (!in(p[i], 0x80, 0xBF)) return 0;
  return len;
}

}  // namespace

std::size_t FindInvalidUtf8(std::string_view text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    if (p[i] < 0x80) {  // ASCII, the common case
      ++i;
      continue;
    }
    std::size_t len = SequenceLength(p + i, n - i);
    if (len == 0) return i;
    i += len;
  }
  return std::string_view::npos;
}

bool IsValidUtf8(std::string_view text) {
  return FindInvalidUtf8(text) == std::string_view::npos;
}

std::string EscapeInvalidUtf8(std::string_view text) {
  std::size_t bad = FindInvalidUtf8(text);
  if (bad == std::string_view::npos) return std::string(text);
  static constexpr char kHex[] = "0123456789ABCDEF";
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::string out(text.substr(0, bad));
  out.reserve(n + 16);
  std::size_t i = bad;
  while (i < n) {
    std::size_t len = SequenceLength(p + i, n - i);
    if (len == 0) {
      out += "\\x";
      out += kHex[p[i] >> 4];
      out += kHex[p[i] & 15];
      ++i;
    } else {
      out.append(text.data() + i, len);
      i += len;
    }
  }
  return out;
}

}  // namespace skeletonlab

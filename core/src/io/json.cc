#include "io/json.h"

#include <charconv>
#include <cmath>
#include <type_traits>

#include "io/text_scan.h"

namespace skeletonlab::io_internal {

Status JsonReader::Error(std::string message) const {
  return LineError(line_, kParseError, std::move(message));
}

void JsonReader::SkipSpace() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') {
      ++line_;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      return;
    }
    ++pos_;
  }
}

JsonReader::Type JsonReader::Peek() {
  SkipSpace();
  if (pos_ >= text_.size()) return Type::kEnd;
  switch (text_[pos_]) {
    case '{':
      return Type::kObject;
    case '[':
      return Type::kArray;
    case '"':
      return Type::kString;
    case 't':
    case 'f':
      return Type::kBool;
    case 'n':
      return Type::kNull;
    default:
      break;
  }
  char c = text_[pos_];
  if (c == '-' || (c >= '0' && c <= '9')) return Type::kNumber;
  return Type::kInvalid;
}

Status JsonReader::Expect(char c, const char* what) {
  SkipSpace();
  if (pos_ >= text_.size())
    return Error(std::string("the text ends where ") + what + " was expected");
  if (text_[pos_] != c)
    return Error(std::string("expected ") + what + ", found " + Quote(text_.substr(pos_, 1)));
  ++pos_;
  return Status::Ok();
}

Status JsonReader::BeginObject() {
  if (first_.size() >= kMaxDepth) return Error("nesting too deep");
  SKL_RETURN_IF_ERROR(Expect('{', "'{'"));
  first_.push_back(true);
  return Status::Ok();
}

Status JsonReader::NextMember(bool* has_member, std::string_view* key) {
  SkipSpace();
  if (pos_ < text_.size() && text_[pos_] == '}') {
    ++pos_;
    first_.pop_back();
    *has_member = false;
    return Status::Ok();
  }
  if (!first_.back()) SKL_RETURN_IF_ERROR(Expect(',', "',' or '}'"));
  first_.back() = false;
  SkipSpace();
  if (pos_ >= text_.size() || text_[pos_] != '"')
    return Error(pos_ >= text_.size()
                     ? "the text ends inside an object"
                     : "expected a member name, found " + Quote(text_.substr(pos_, 1)));
  SKL_RETURN_IF_ERROR(ReadString(key, &key_storage_));
  SKL_RETURN_IF_ERROR(Expect(':', "':'"));
  *has_member = true;
  return Status::Ok();
}

Status JsonReader::BeginArray() {
  if (first_.size() >= kMaxDepth) return Error("nesting too deep");
  SKL_RETURN_IF_ERROR(Expect('[', "'['"));
  first_.push_back(true);
  return Status::Ok();
}

Status JsonReader::NextElement(bool* has_element) {
  SkipSpace();
  if (pos_ < text_.size() && text_[pos_] == ']') {
    ++pos_;
    first_.pop_back();
    *has_element = false;
    return Status::Ok();
  }
  if (pos_ >= text_.size()) return Error("the text ends inside an array");
  if (!first_.back()) SKL_RETURN_IF_ERROR(Expect(',', "',' or ']'"));
  first_.back() = false;
  *has_element = true;
  return Status::Ok();
}

namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void AppendUtf8(std::string* out, std::uint32_t cp) {
  if (cp < 0x80) {
    *out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    *out += static_cast<char>(0xC0 | (cp >> 6));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += static_cast<char>(0xE0 | (cp >> 12));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    *out += static_cast<char>(0xF0 | (cp >> 18));
    *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

}  // namespace

Status JsonReader::ReadString(std::string_view* out, std::string* storage) {
  SKL_RETURN_IF_ERROR(Expect('"', "a string"));
  const std::size_t start = pos_;
  // Fast path: no escapes.
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '"') {
      *out = text_.substr(start, pos_ - start);
      ++pos_;
      return Status::Ok();
    }
    if (c == '\\') break;
    if (static_cast<unsigned char>(c) < 0x20) return Error("a control character inside a string");
    ++pos_;
  }
  storage->assign(text_.substr(start, pos_ - start));
  while (pos_ < text_.size()) {
    char c = text_[pos_++];
    if (c == '"') {
      *out = *storage;
      return Status::Ok();
    }
    if (static_cast<unsigned char>(c) < 0x20) return Error("a control character inside a string");
    if (c != '\\') {
      *storage += c;
      continue;
    }
    if (pos_ >= text_.size()) break;
    char e = text_[pos_++];
    switch (e) {
      case '"':
        *storage += '"';
        break;
      case '\\':
        *storage += '\\';
        break;
      case '/':
        *storage += '/';
        break;
      case 'b':
        *storage += '\b';
        break;
      case 'f':
        *storage += '\f';
        break;
      case 'n':
        *storage += '\n';
        break;
      case 'r':
        *storage += '\r';
        break;
      case 't':
        *storage += '\t';
        break;
      case 'u': {
        auto hex4 = [&](std::uint32_t* v) {
          if (pos_ + 4 > text_.size()) return false;
          *v = 0;
          for (int i = 0; i < 4; ++i) {
            int h = HexValue(text_[pos_ + i]);
            if (h < 0) return false;
            *v = *v * 16 + static_cast<std::uint32_t>(h);
          }
          pos_ += 4;
          return true;
        };
        std::uint32_t cp;
        if (!hex4(&cp)) return Error("a bad \\u escape");
        if (cp >= 0xD800 && cp < 0xDC00) {
          std::uint32_t low;
          if (pos_ + 2 <= text_.size() && text_[pos_] == '\\' && text_[pos_ + 1] == 'u') {
            pos_ += 2;
            if (!hex4(&low) || low < 0xDC00 || low >= 0xE000) return Error("a bad surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else {
            return Error("a lone surrogate");
          }
        } else if (cp >= 0xDC00 && cp < 0xE000) {
          return Error("a lone surrogate");
        }
        AppendUtf8(storage, cp);
        break;
      }
      default:
        return Error("a bad escape \\" + std::string(1, e));
    }
  }
  return Error("the text ends inside a string");
}

Status JsonReader::ReadString(std::string* out) {
  std::string_view v;
  std::string storage;
  SKL_RETURN_IF_ERROR(ReadString(&v, &storage));
  out->assign(v);
  return Status::Ok();
}

Status JsonReader::NumberToken(std::string_view* token) {
  SkipSpace();
  const std::size_t start = pos_;
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E') {
      ++pos_;
    } else {
      break;
    }
  }
  if (pos_ == start) {
    return Error(pos_ >= text_.size() ? "the text ends where a number was expected"
                                      : "expected a number, found " + Quote(text_.substr(pos_, 8)));
  }
  *token = text_.substr(start, pos_ - start);
  // JSON's grammar: no leading '+', no leading zeros, digits around '.'.
  std::string_view t = *token;
  std::size_t i = t[0] == '-' ? 1 : 0;
  if (i >= t.size() || !(t[i] >= '0' && t[i] <= '9') ||
      (t[i] == '0' && i + 1 < t.size() && t[i + 1] >= '0' && t[i + 1] <= '9'))
    return Error("not a JSON number: " + Quote(t));
  return Status::Ok();
}

Status JsonReader::ReadDouble(double* out) {
  std::string_view tok;
  SKL_RETURN_IF_ERROR(NumberToken(&tok));
  switch (ParseDouble(tok, out)) {
    case NumberResult::kOk:
      if (std::isfinite(*out)) return Status::Ok();
      [[fallthrough]];
    case NumberResult::kOutOfRange:
      return LineError(line_, kNonFinite, Quote(tok) + " is not a finite number");
    case NumberResult::kNotANumber:
      break;
  }
  return Error("not a JSON number: " + Quote(tok));
}

Status JsonReader::ReadInt(std::int64_t* out) {
  std::string_view tok;
  SKL_RETURN_IF_ERROR(NumberToken(&tok));
  const char* b = tok.data();
  auto r = std::from_chars(b, b + tok.size(), *out);
  if (r.ec != std::errc() || r.ptr != b + tok.size())
    return Error("expected an integer, found " + Quote(tok));
  return Status::Ok();
}

Status JsonReader::ReadUint(std::uint64_t* out) {
  std::string_view tok;
  SKL_RETURN_IF_ERROR(NumberToken(&tok));
  const char* b = tok.data();
  auto r = std::from_chars(b, b + tok.size(), *out);
  if (r.ec != std::errc() || r.ptr != b + tok.size())
    return Error("expected an integer >= 0, found " + Quote(tok));
  return Status::Ok();
}

Status JsonReader::ReadBool(bool* out) {
  SkipSpace();
  if (text_.substr(pos_, 4) == "true") {
    pos_ += 4;
    *out = true;
    return Status::Ok();
  }
  if (text_.substr(pos_, 5) == "false") {
    pos_ += 5;
    *out = false;
    return Status::Ok();
  }
  return Error("expected true or false, found " + Quote(text_.substr(pos_, 8)));
}

bool JsonReader::ReadNullIfPresent() {
  SkipSpace();
  if (text_.substr(pos_, 4) == "null") {
    pos_ += 4;
    return true;
  }
  return false;
}

Status JsonReader::SkipValue() { return SkipValueAt(static_cast<int>(first_.size())); }

Status JsonReader::SkipValueAt(int depth) {
  if (depth >= kMaxDepth) return Error("nesting too deep");
  switch (Peek()) {
    case Type::kObject: {
      SKL_RETURN_IF_ERROR(BeginObject());
      bool more;
      std::string_view key;
      while (true) {
        SKL_RETURN_IF_ERROR(NextMember(&more, &key));
        if (!more) return Status::Ok();
        SKL_RETURN_IF_ERROR(SkipValueAt(depth + 1));
      }
    }
    case Type::kArray: {
      SKL_RETURN_IF_ERROR(BeginArray());
      bool more;
      while (true) {
        SKL_RETURN_IF_ERROR(NextElement(&more));
        if (!more) return Status::Ok();
        SKL_RETURN_IF_ERROR(SkipValueAt(depth + 1));
      }
    }
    case Type::kString: {
      std::string_view v;
      std::string storage;
      return ReadString(&v, &storage);
    }
    case Type::kNumber: {
      double d;
      return ReadDouble(&d);
    }
    case Type::kBool: {
      bool b;
      return ReadBool(&b);
    }
    case Type::kNull:
      if (ReadNullIfPresent()) return Status::Ok();
      return Error("expected null");
    case Type::kEnd:
      return Error("the text ends where a value was expected");
    case Type::kInvalid:
      break;
  }
  return Error("expected a value, found " + Quote(text_.substr(pos_, 8)));
}

Status JsonReader::ExpectEnd() {
  SkipSpace();
  if (pos_ < text_.size())
    return Error("unexpected text after the document: " + Quote(text_.substr(pos_, 8)));
  return Status::Ok();
}

namespace {

// A JSON number at [p, end): the first character a digit or '-', no leading
// zeros; parsed with std::from_chars. Returns the end of the number or nullptr.
template <typename T>
const char* CanonicalNumber(const char* p, const char* end, T* out) {
  const char* q = p;
  if (q < end && *q == '-') ++q;
  if (q >= end || *q < '0' || *q > '9') return nullptr;
  if (*q == '0' && q + 1 < end && q[1] >= '0' && q[1] <= '9') return nullptr;
  auto r = std::from_chars(p, end, *out);
  if (r.ec != std::errc()) return nullptr;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(*out) || r.ptr[-1] == '.') return nullptr;
  }
  return r.ptr;
}

bool Literal(const char*& p, const char* end, std::string_view lit) {
  if (static_cast<std::size_t>(end - p) < lit.size() || std::string_view(p, lit.size()) != lit)
    return false;
  p += lit.size();
  return true;
}

}  // namespace

bool JsonReader::TryCanonicalNode(std::uint64_t* id, double xyzr[4], bool* articulation,
                                  std::uint32_t* type, bool* locked) {
  SkipSpace();
  const char* p = text_.data() + pos_;
  const char* end = text_.data() + text_.size();
  static constexpr std::string_view kKeys[4] = {",\"x\":", ",\"y\":", ",\"z\":", ",\"r\":"};
  if (!Literal(p, end, "{\"id\":")) return false;
  if (p >= end || *p == '-' || !(p = CanonicalNumber(p, end, id))) return false;
  for (int k = 0; k < 4; ++k) {
    if (!Literal(p, end, kKeys[k])) return false;
    if (!(p = CanonicalNumber(p, end, &xyzr[k]))) return false;
  }
  bool flag = Literal(p, end, ",\"articulation\":true");
  if (!flag) Literal(p, end, ",\"articulation\":false");
  std::uint64_t t = 0;
  if (Literal(p, end, ",\"type\":")) {
    if (p >= end || *p == '-' || !(p = CanonicalNumber(p, end, &t)) || t > 0xffffffffu)
      return false;
  }
  bool lock = Literal(p, end, ",\"locked\":true");
  if (!lock) Literal(p, end, ",\"locked\":false");
  if (!Literal(p, end, "}")) return false;
  *articulation = flag;
  *type = static_cast<std::uint32_t>(t);
  *locked = lock;
  pos_ = static_cast<std::size_t>(p - text_.data());
  return true;
}

bool JsonReader::TryCanonicalPair(std::uint64_t* a, std::uint64_t* b) {
  SkipSpace();
  const char* p = text_.data() + pos_;
  const char* end = text_.data() + text_.size();
  if (!Literal(p, end, "[") || p >= end || *p == '-' || !(p = CanonicalNumber(p, end, a)))
    return false;
  if (!Literal(p, end, ",") || p >= end || *p == '-' || !(p = CanonicalNumber(p, end, b)))
    return false;
  if (!Literal(p, end, "]")) return false;
  pos_ = static_cast<std::size_t>(p - text_.data());
  return true;
}

void AppendJsonString(std::string* out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  *out += '"';
  for (char c : s) {
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\r':
        *out += "\\r";
        break;
      case '\t':
        *out += "\\t";
        break;
      case '\b':
        *out += "\\b";
        break;
      case '\f':
        *out += "\\f";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          *out += "\\u00";
          *out += kHex[(c >> 4) & 0xF];
          *out += kHex[c & 0xF];
        } else {
          *out += c;
        }
    }
  }
  *out += '"';
}

}  // namespace skeletonlab::io_internal

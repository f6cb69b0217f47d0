#include "store/commit_journal.h"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <sys/uio.h>

#if defined(__x86_64__)
#include <nmmintrin.h>
#endif
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <vector>

#include "log.h"

namespace skeletonlab::server {
namespace {

// The record format's version and kind, the first byte of every encoded
// record: a commit, or a new document.
constexpr std::uint8_t kRecordFormat = 1;
constexpr std::uint8_t kCreateFormat = 2;
// A frame's header: payload length and CRC.
constexpr std::size_t kHeader = 8;
// No record is larger (a commit's delta is bounded far below by the request
// size limit); a larger length is a torn or foreign frame.
constexpr std::uint32_t kMaxPayload = 1u << 30;

class Writer {
 public:
  explicit Writer(std::string* out) : out_(out) {}
  void U8(std::uint8_t v) { out_->push_back(static_cast<char>(v)); }
  void Varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_->push_back(static_cast<char>(v | 0x80));
      v >>= 7;
    }
    out_->push_back(static_cast<char>(v));
  }
  void Int(std::int64_t v) { Varint(static_cast<std::uint64_t>(v)); }
  void Str(std::string_view s) {
    Varint(s.size());
    out_->append(s);
  }
  // The calls a record's field list (RecordFields) makes; Reader takes the same.
  void Field(std::uint64_t v) { Varint(v); }
  void Field(std::int64_t v) { Int(v); }
  void Field(int v) { Int(v); }
  void Field(bool v) { U8(v); }
  void Field(std::string_view s) { Str(s); }
  template <typename E>
  void Kind(E e, E /*max*/) {
    U8(static_cast<std::uint8_t>(e));
  }
  template <typename T>
  void Optional(const std::optional<T>& o) {
    U8(o.has_value());
    if (o) Field(*o);
  }
  template <typename T, typename F>
  void Optional(const std::optional<T>& o, F&& fields) {
    U8(o.has_value());
    if (o) fields(*o);
  }
  template <typename T, typename F>
  void List(const std::vector<T>& items, F&& fields) {
    Varint(items.size());
    for (const T& item : items) fields(item);
  }

 private:
  std::string* out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  bool done() const { return pos_ == in_.size(); }
  std::size_t pos() const { return pos_; }
  std::uint8_t U8() {
    if (pos_ >= in_.size()) return Fail();
    return static_cast<std::uint8_t>(in_[pos_++]);
  }
  std::uint64_t Varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= in_.size()) return Fail();
      auto b = static_cast<std::uint8_t>(in_[pos_++]);
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    return Fail();
  }
  std::int64_t Int() { return static_cast<std::int64_t>(Varint()); }
  std::string Str() {
    std::uint64_t n = Varint();
    if (!ok_ || n > in_.size() - pos_) return Fail(), std::string();
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  bool Flag() { return U8() != 0; }
  void Field(std::uint64_t& v) { v = Varint(); }
  void Field(std::int64_t& v) { v = Int(); }
  void Field(int& v) { v = static_cast<int>(Int()); }
  void Field(bool& v) { v = Flag(); }
  void Field(std::string& s) { s = Str(); }
  // An enum's value, at most `max` (else the record is malformed).
  template <typename E>
  void Kind(E& e, E max) {
    std::uint8_t k = U8();
    if (k > static_cast<std::uint8_t>(max)) Fail();
    else e = static_cast<E>(k);
  }
  template <typename T>
  void Optional(std::optional<T>& o) {
    if (Flag()) Field(o.emplace());
  }
  template <typename T, typename F>
  void Optional(std::optional<T>& o, F&& fields) {
    if (Flag()) fields(o.emplace());
  }
  // Items are read while bytes are left, so that a bad count cannot reserve
  // memory it does not describe.
  template <typename T, typename F>
  void List(std::vector<T>& items, F&& fields) {
    for (std::uint64_t n = Varint(); ok_ && n > 0; --n) fields(items.emplace_back());
  }

 private:
  std::uint8_t Fail() {
    ok_ = false;
    pos_ = in_.size();
    return 0;
  }
  std::string_view in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78): by the processor's
// crc32 instruction where it has one (SSE 4.2), else by a table.
const std::array<std::uint32_t, 256>& CrcTable() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0x82F63B78u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

std::uint32_t CrcByTable(std::string_view bytes, std::uint32_t c) {
  const auto& t = CrcTable();
  for (char ch : bytes) c = t[(c ^ static_cast<std::uint8_t>(ch)) & 0xff] ^ (c >> 8);
  return c;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) std::uint32_t CrcByInstruction(std::string_view bytes,
                                                                 std::uint32_t c) {
  const char* p = bytes.data();
  std::size_t n = bytes.size();
  std::uint64_t c64 = c;
  for (; n >= 8; p += 8, n -= 8) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    c64 = _mm_crc32_u64(c64, v);
  }
  c = static_cast<std::uint32_t>(c64);
  for (; n > 0; ++p, --n) c = _mm_crc32_u8(c, static_cast<std::uint8_t>(*p));
  return c;
}
#endif

void PutU32(std::string* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint32_t GetU32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(p[i])) << (8 * i);
  return v;
}

Status IoError(const std::string& what, int err) {
  if (err == ENOSPC || err == EDQUOT)
    return Status::ResourceExhausted("the store's disk is full: " + what + ": " + std::strerror(err));
  return Status::Internal("store: " + what + ": " + std::strerror(err));
}

// The fields of each record, in order, once for both directions: IO is Writer
// (the records are const) or Reader.
template <typename IO, typename R>
void RevisionFields(IO& io, R& r) {
  io.Field(r.revision);
  io.Field(r.author);
  io.Field(r.time_ms);
  io.Field(r.op);
  io.Field(r.kind);
  io.Field(r.summary);
  io.Field(r.delta);
  io.Optional(r.of_revision);
}

template <typename IO, typename C>
void CountFields(IO& io, C& c) {
  for (auto* v : {&c.links, &c.components, &c.loops, &c.branches, &c.leaf, &c.joint,
                  &c.branching, &c.articulation, &c.isolated})
    io.Field(*v);
}

template <typename IO, typename R>
void CommitFields(IO& io, R& r) {
  io.Field(r.document);
  RevisionFields(io, r.revision);
  io.Field(r.update_time_ms);
  io.Field(r.nodes);
  io.Optional(r.counts, [&](auto& c) { CountFields(io, c); });
  io.List(r.stack_changes, [&](auto& c) {
    io.Kind(c.kind, StackChange::Kind::kDeleteThrough);
    io.Field(c.user);
    io.Field(c.stack);
    io.Field(c.seq);
    io.Field(c.step);
  });
  io.List(r.selections, [&](auto& user_blob) {
    io.Field(user_blob.first);
    io.Field(user_blob.second);
  });
  io.List(r.annotations, [&](auto& a) {
    io.Kind(a.kind, AnnotationRow::Kind::kReview);
    io.Field(a.key);
    io.Field(a.state);
    io.Field(a.revision);
    io.Field(a.time_ms);
    io.Field(a.user);
    io.Field(a.op);
    io.Field(a.summary);
    io.Field(a.nodes);
    io.Field(a.seq);
  });
  io.Field(r.request_user);
  io.Field(r.request_id);
  io.Field(r.request_response);
  io.Field(r.lease_epoch);
  io.Optional(r.snapshot);
  io.Field(r.snapshot_revision);
  io.Field(r.write_row);
}

template <typename IO, typename Row, typename Rev, typename Snapshot>
void CreateFields(IO& io, Row& row, Rev& first, Snapshot& snapshot) {
  io.Field(row.id);
  io.Field(row.name);
  io.Field(row.owner);
  io.Field(row.create_time_ms);
  io.Field(row.update_time_ms);
  io.Field(row.revision);
  io.Field(row.mesh);
  io.Field(row.nodes);
  io.Optional(row.counts, [&](auto& c) { CountFields(io, c); });
  RevisionFields(io, first);
  io.Field(snapshot);
}

}  // namespace

std::uint32_t Crc32c(std::string_view bytes, std::uint32_t crc) {
  std::uint32_t c = crc ^ 0xFFFFFFFFu;
#if defined(__x86_64__)
  static const bool instruction = __builtin_cpu_supports("sse4.2");
  c = instruction ? CrcByInstruction(bytes, c) : CrcByTable(bytes, c);
#else
  c = CrcByTable(bytes, c);
#endif
  return c ^ 0xFFFFFFFFu;
}

std::string EncodeCommitRecord(const CommitRecord& r) {
  std::string out;
  out.reserve(128 + r.revision.delta.size() + r.request_response.size());
  Writer w(&out);
  w.U8(kRecordFormat);
  CommitFields(w, r);
  return out;
}

StatusOr<CommitRecord> DecodeCommitRecord(std::string_view bytes) {
  Reader in(bytes);
  if (in.U8() != kRecordFormat)
    return Status(StatusCode::kDataLoss, "a journal record of an unknown format");
  CommitRecord r;
  CommitFields(in, r);
  if (!in.ok() || !in.done())
    return Status(StatusCode::kDataLoss, "a journal record is truncated or malformed");
  return r;
}

std::string EncodeCreateRecord(const DocumentRow& row, const RevisionRow& first,
                               std::string_view snapshot) {
  std::string out;
  out.reserve(128 + snapshot.size());
  Writer w(&out);
  w.U8(kCreateFormat);
  CreateFields(w, row, first, snapshot);
  return out;
}

bool IsCreateRecord(std::string_view bytes) {
  return !bytes.empty() && static_cast<std::uint8_t>(bytes[0]) == kCreateFormat;
}

StatusOr<CreateRecord> DecodeCreateRecord(std::string_view bytes) {
  Reader in(bytes);
  if (in.U8() != kCreateFormat)
    return Status(StatusCode::kDataLoss, "a journal record of an unknown format");
  CreateRecord r;
  CreateFields(in, r.row, r.first, r.snapshot);
  if (!in.ok() || !in.done())
    return Status(StatusCode::kDataLoss, "a journal record is truncated or malformed");
  return r;
}

StatusOr<std::unique_ptr<CommitJournal>> CommitJournal::Open(const std::string& path,
                                                             std::uint64_t applied_seq,
                                                             std::vector<Entry>* unapplied) {
  int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return Status::FailedPrecondition("cannot open the journal " + path + ": " +
                                      std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    int err = errno;
    close(fd);
    return Status::FailedPrecondition("cannot read the journal " + path + ": " +
                                      std::strerror(err));
  }
  std::string data(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < data.size()) {
    ssize_t n = pread(fd, data.data() + got, data.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = n < 0 ? errno : EIO;
      close(fd);
      return Status::FailedPrecondition("cannot read the journal " + path + ": " +
                                        std::strerror(err));
    }
    got += static_cast<std::size_t>(n);
  }
  std::uint64_t next_seq = applied_seq + 1;
  std::size_t pos = 0;
  while (data.size() - pos >= kHeader) {
    std::uint32_t len = GetU32(data.data() + pos);
    std::uint32_t crc = GetU32(data.data() + pos + 4);
    if (len == 0 || len > kMaxPayload || len > data.size() - pos - kHeader) break;
    std::string_view payload(data.data() + pos + kHeader, len);
    if (Crc32c(payload) != crc) break;
    Reader in(payload);
    std::uint64_t seq = in.Varint();
    if (!in.ok()) break;
    std::size_t head = in.pos();
    if (seq > applied_seq) {
      if (!unapplied->empty() && seq <= unapplied->back().seq) break;  // out of order: torn
      unapplied->push_back({seq, std::string(payload.substr(head))});
      next_seq = seq + 1;
    }
    pos += kHeader + len;
  }
  if (pos < data.size()) {
    Log(LogLevel::kWarning, "journal tail dropped",
        {{"path", path},
         {"kept_bytes", std::to_string(pos)},
         {"dropped_bytes", std::to_string(data.size() - pos)}});
    if (ftruncate(fd, static_cast<off_t>(pos)) != 0) {
      int err = errno;
      close(fd);
      return Status::FailedPrecondition("cannot cut the journal " + path + ": " +
                                        std::strerror(err));
    }
  }
  return std::unique_ptr<CommitJournal>(new CommitJournal(fd, path, pos, next_seq));
}

CommitJournal::~CommitJournal() { close(fd_); }

Status CommitJournal::Append(const std::vector<std::string_view>& records,
                             std::vector<std::uint64_t>* seqs) {
  seqs->clear();
  // Each frame is its header and seq (in heads_) and the record's own bytes,
  // written together by one pwritev: a large record is not copied.
  heads_.clear();
  heads_.reserve(records.size());
  std::uint64_t seq = next_seq_;
  std::size_t total = 0;
  for (std::string_view r : records) {
    std::string seq_bytes;
    Writer(&seq_bytes).Varint(seq);
    std::string head;
    PutU32(&head, static_cast<std::uint32_t>(seq_bytes.size() + r.size()));
    PutU32(&head, Crc32c(r, Crc32c(seq_bytes)));
    head += seq_bytes;
    total += head.size() + r.size();
    heads_.push_back(std::move(head));
    seqs->push_back(seq++);
  }
  std::vector<iovec> iov;
  iov.reserve(2 * records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    iov.push_back({heads_[i].data(), heads_[i].size()});
    iov.push_back({const_cast<char*>(records[i].data()), records[i].size()});
  }
  std::size_t done = 0, first = 0;
  while (done < total) {
    // At most IOV_MAX buffers per call; a short write goes on where it stopped.
    int count = static_cast<int>(std::min<std::size_t>(iov.size() - first, IOV_MAX));
    ssize_t n = pwritev(fd_, iov.data() + first, count, static_cast<off_t>(size_ + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = n < 0 ? errno : ENOSPC;
      // All or nothing: what was written of this group goes again.
      if (ftruncate(fd_, static_cast<off_t>(size_)) != 0)
        Log(LogLevel::kError, "journal not cut back after a failed write",
            {{"path", path_}, {"error", std::strerror(errno)}});
      seqs->clear();
      return IoError("writing the journal", err);
    }
    done += static_cast<std::size_t>(n);
    for (auto left = static_cast<std::size_t>(n); left > 0;) {
      std::size_t step = std::min(left, iov[first].iov_len);
      iov[first].iov_base = static_cast<char*>(iov[first].iov_base) + step;
      iov[first].iov_len -= step;
      left -= step;
      if (iov[first].iov_len == 0) ++first;
    }
    while (first < iov.size() && iov[first].iov_len == 0) ++first;
  }
  size_ += total;
  next_seq_ = seq;
  return Status::Ok();
}

Status CommitJournal::Clear() {
  if (size_ == 0) return Status::Ok();
  if (ftruncate(fd_, 0) != 0) return IoError("emptying the journal", errno);
  size_ = 0;
  return Status::Ok();
}

}  // namespace skeletonlab::server

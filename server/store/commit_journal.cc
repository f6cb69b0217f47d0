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

void PutRevision(Writer& w, const RevisionRow& r) {
  w.Varint(r.revision);
  w.Str(r.author);
  w.Int(r.time_ms);
  w.Str(r.op);
  w.Str(r.kind);
  w.Str(r.summary);
  w.Str(r.delta);
  w.U8(r.of_revision.has_value());
  if (r.of_revision) w.Varint(*r.of_revision);
}

void GetRevision(Reader& in, RevisionRow* r) {
  r->revision = in.Varint();
  r->author = in.Str();
  r->time_ms = in.Int();
  r->op = in.Str();
  r->kind = in.Str();
  r->summary = in.Str();
  r->delta = in.Str();
  if (in.Flag()) r->of_revision = in.Varint();
}

void PutCounts(Writer& w, const std::optional<DocumentCounts>& c) {
  w.U8(c.has_value());
  if (!c) return;
  for (std::uint64_t v : {c->links, c->components, c->loops, c->branches, c->leaf, c->joint,
                          c->branching, c->articulation, c->isolated})
    w.Varint(v);
}

void GetCounts(Reader& in, std::optional<DocumentCounts>* out) {
  if (!in.Flag()) return;
  DocumentCounts c;
  for (std::uint64_t* v : {&c.links, &c.components, &c.loops, &c.branches, &c.leaf, &c.joint,
                           &c.branching, &c.articulation, &c.isolated})
    *v = in.Varint();
  *out = c;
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
  w.Str(r.document);
  PutRevision(w, r.revision);
  w.Int(r.update_time_ms);
  w.Varint(r.nodes);
  PutCounts(w, r.counts);
  w.Varint(r.stack_changes.size());
  for (const StackChange& c : r.stack_changes) {
    w.U8(static_cast<std::uint8_t>(c.kind));
    w.Str(c.user);
    w.Int(c.stack);
    w.Varint(c.seq);
    w.Str(c.step);
  }
  w.Varint(r.selections.size());
  for (const auto& [user, blob] : r.selections) {
    w.Str(user);
    w.Str(blob);
  }
  w.Varint(r.annotations.size());
  for (const AnnotationRow& a : r.annotations) {
    w.U8(static_cast<std::uint8_t>(a.kind));
    w.Str(a.key);
    w.Str(a.state);
    w.Varint(a.revision);
    w.Int(a.time_ms);
    w.Str(a.user);
    w.Str(a.op);
    w.Str(a.summary);
    w.Varint(a.nodes);
    w.Varint(a.seq);
  }
  w.Str(r.request_user);
  w.Str(r.request_id);
  w.Str(r.request_response);
  w.Varint(r.lease_epoch);
  w.U8(r.snapshot.has_value());
  if (r.snapshot) w.Str(*r.snapshot);
  w.Varint(r.snapshot_revision);
  w.U8(r.write_row);
  return out;
}

StatusOr<CommitRecord> DecodeCommitRecord(std::string_view bytes) {
  Reader in(bytes);
  if (in.U8() != kRecordFormat)
    return Status(StatusCode::kDataLoss, "a journal record of an unknown format");
  CommitRecord r;
  r.document = in.Str();
  GetRevision(in, &r.revision);
  r.update_time_ms = in.Int();
  r.nodes = in.Varint();
  GetCounts(in, &r.counts);
  // Counts are checked against what is left, so that a bad count cannot
  // reserve memory it does not describe.
  for (std::uint64_t n = in.Varint(); in.ok() && n > 0; --n) {
    StackChange c;
    std::uint8_t kind = in.U8();
    if (kind > static_cast<std::uint8_t>(StackChange::Kind::kDeleteThrough))
      return Status(StatusCode::kDataLoss, "a journal record with a bad stack change");
    c.kind = static_cast<StackChange::Kind>(kind);
    c.user = in.Str();
    c.stack = static_cast<int>(in.Int());
    c.seq = in.Varint();
    c.step = in.Str();
    r.stack_changes.push_back(std::move(c));
  }
  for (std::uint64_t n = in.Varint(); in.ok() && n > 0; --n) {
    std::string user = in.Str();
    std::string blob = in.Str();
    r.selections.emplace_back(std::move(user), std::move(blob));
  }
  for (std::uint64_t n = in.Varint(); in.ok() && n > 0; --n) {
    AnnotationRow a;
    std::uint8_t kind = in.U8();
    if (kind > static_cast<std::uint8_t>(AnnotationRow::Kind::kReview))
      return Status(StatusCode::kDataLoss, "a journal record with a bad annotation");
    a.kind = static_cast<AnnotationRow::Kind>(kind);
    a.key = in.Str();
    a.state = in.Str();
    a.revision = in.Varint();
    a.time_ms = in.Int();
    a.user = in.Str();
    a.op = in.Str();
    a.summary = in.Str();
    a.nodes = in.Varint();
    a.seq = in.Varint();
    r.annotations.push_back(std::move(a));
  }
  r.request_user = in.Str();
  r.request_id = in.Str();
  r.request_response = in.Str();
  r.lease_epoch = in.Varint();
  if (in.Flag()) r.snapshot = in.Str();
  r.snapshot_revision = in.Varint();
  r.write_row = in.Flag();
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
  w.Str(row.id);
  w.Str(row.name);
  w.Str(row.owner);
  w.Int(row.create_time_ms);
  w.Int(row.update_time_ms);
  w.Varint(row.revision);
  w.Str(row.mesh);
  w.Varint(row.nodes);
  PutCounts(w, row.counts);
  PutRevision(w, first);
  w.Str(snapshot);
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
  r.row.id = in.Str();
  r.row.name = in.Str();
  r.row.owner = in.Str();
  r.row.create_time_ms = in.Int();
  r.row.update_time_ms = in.Int();
  r.row.revision = in.Varint();
  r.row.mesh = in.Str();
  r.row.nodes = in.Varint();
  GetCounts(in, &r.row.counts);
  GetRevision(in, &r.first);
  r.snapshot = in.Str();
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

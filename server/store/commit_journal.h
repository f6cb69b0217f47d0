// The commit journal of the embedded store (docs/architecture.md, "Store"):
// an append-only file beside the SQLite database that makes an edit durable
// with one write(2), so that the edit is acknowledged without waiting for
// SQLite's B-trees and WAL pages. The store writes the journaled records into
// SQLite afterwards, in batches (SqliteStore), and empties the file once they
// are all there.
//
// A crash or kill -9 after write(2) returned loses nothing: the bytes are in
// the kernel's page cache, and the next open finds every record that SQLite
// does not hold yet. Each record is framed with its length and a CRC-32C, and
// carries a sequence number; the database keeps the number of the last record
// it holds (meta.journal_seq, written in the transaction that applies it), so
// a record is applied exactly once. A torn tail (a crash inside a write, or a
// power loss under `--sync normal`, which promises nothing there) ends the
// readable journal: the records before it are kept, the rest is dropped.
//
// File format: records, each
//   u32 payload length (little-endian), u32 CRC-32C of the payload,
//   payload = varint seq, then EncodeCommitRecord's bytes.
//
// Thread-safety: CommitJournal is not thread-safe; its owner serializes calls.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/status.h"
#include "store/store.h"

namespace skeletonlab::server {

// A CommitRecord as bytes, and back (every field; the format of this build:
// the journal is emptied at every clean shutdown and read by the same build
// at the next start; a record of another format version is DATA_LOSS).
std::string EncodeCommitRecord(const CommitRecord& record);
StatusOr<CommitRecord> DecodeCommitRecord(std::string_view bytes);

// A new document (Store::CreateDocument's arguments) as bytes, and back.
// IsCreateRecord tells the two kinds of record apart.
struct CreateRecord {
  DocumentRow row;
  RevisionRow first;
  std::string snapshot;
};
std::string EncodeCreateRecord(const DocumentRow& row, const RevisionRow& first,
                               std::string_view snapshot);
StatusOr<CreateRecord> DecodeCreateRecord(std::string_view bytes);
bool IsCreateRecord(std::string_view bytes);

// CRC-32C (Castagnoli, as iSCSI and ext4 use it) of `bytes`; `crc`, the CRC
// of bytes before them, continues it (Crc32c(b, Crc32c(a)) == Crc32c(a + b)).
std::uint32_t Crc32c(std::string_view bytes, std::uint32_t crc = 0);

class CommitJournal {
 public:
  struct Entry {
    std::uint64_t seq = 0;
    std::string record;  // EncodeCommitRecord's bytes
  };

  // Opens the journal at `path`, creating it. `unapplied` receives the intact
  // records whose seq is above `applied_seq`, in order; `next_seq` the seq the
  // next Append gives (above every seq seen and `applied_seq`). A torn tail is
  // cut off the file (and logged). Errors: the file cannot be opened or read
  // (FAILED_PRECONDITION).
  static StatusOr<std::unique_ptr<CommitJournal>> Open(const std::string& path,
                                                       std::uint64_t applied_seq,
                                                       std::vector<Entry>* unapplied);
  ~CommitJournal();
  CommitJournal(const CommitJournal&) = delete;
  CommitJournal& operator=(const CommitJournal&) = delete;

  // Appends `records` in one write, giving each the next seq (returned in
  // order in `seqs`). All or nothing: on an error (a full disk:
  // RESOURCE_EXHAUSTED; others INTERNAL) the file is cut back to where it was
  // and no seq is used.
  Status Append(const std::vector<std::string_view>& records, std::vector<std::uint64_t>* seqs);

  // Empties the file (every record is applied). Errors: INTERNAL.
  Status Clear();

  std::uint64_t bytes() const { return size_; }
  std::uint64_t next_seq() const { return next_seq_; }

 private:
  CommitJournal(int fd, std::string path, std::uint64_t size, std::uint64_t next_seq)
      : fd_(fd), path_(std::move(path)), size_(size), next_seq_(next_seq) {}
  int fd_;
  std::string path_;
  std::uint64_t size_;
  std::uint64_t next_seq_;
  std::vector<std::string> heads_;  // reused by Append
};

}  // namespace skeletonlab::server

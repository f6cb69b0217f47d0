// Whole-file text reading and writing for the skeleton formats.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "skeletonlab/status.h"

namespace skeletonlab {

// The bytes of the file at `path`. NOT_FOUND when it does not exist,
// INVALID_ARGUMENT when it is a directory, PERMISSION_DENIED when it cannot be
// opened, DATA_LOSS on a read error. An empty file is returned as "" (the
// readers refuse it with INVALID_ARGUMENT).
StatusOr<std::string> ReadTextFile(const std::string& path);

// A read-only view of a whole file: memory-mapped when it is a regular file
// (no copy), else read into memory. Errors as ReadTextFile. Move-only.
class FileView {
 public:
  static StatusOr<FileView> Open(const std::string& path);
  FileView(FileView&& other) noexcept;
  FileView& operator=(FileView&& other) noexcept;
  FileView(const FileView&) = delete;
  FileView& operator=(const FileView&) = delete;
  ~FileView();

  std::string_view text() const { return text_; }

 private:
  FileView() = default;
  void Release();

  std::string_view text_;
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::string owned_;  // when not mapped
};

// Writes `content` to `path` atomically: a temporary file beside it, flushed,
// then renamed over `path`, so a crash never leaves a half-written file.
// NOT_FOUND when the directory does not exist, PERMISSION_DENIED when it cannot
// be written, DATA_LOSS on a write error.
Status WriteTextFile(const std::string& path, std::string_view content);

}  // namespace skeletonlab

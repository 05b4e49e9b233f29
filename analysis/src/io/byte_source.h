// SPDX-License-Identifier: GPL-2.0-only
// A dump file as a stream of bytes: plain files as they are, gzip files (magic 1f 8b)
// through zlib's inflate, member after member; bytes after the last complete member
// that do not start another member are trailing garbage (a warning on stderr, the data
// before them are used).
#pragma once
#include <zlib.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/file_ptr.h"

namespace bga {

class ByteSource {
 public:
  // inbuf: size of the compressed-input buffer (small for peeking at a file's head).
  // Throws InputError if the file cannot be opened (or is a directory).
  explicit ByteSource(const std::string &path, size_t inbuf = size_t(1) << 20);
  ~ByteSource();
  ByteSource(const ByteSource &) = delete;
  ByteSource &operator=(const ByteSource &) = delete;
  bool gzip() const { return gzip_; }
  // bytes of the file consumed so far (compressed bytes for gzip)
  uint64_t offset() const { return raw_read_ - avail_; }

  // Reads up to n bytes; 0 at the end. Throws InputError on a read error or a
  // corrupt / truncated gzip member.
  size_t read(char *dst, size_t n);

 private:
  // Moves the unread input to the front and reads more; false if nothing was added.
  bool refill();

  std::string path_;
  FilePtr fp_;
  std::vector<unsigned char> in_;
  size_t next_ = 0, avail_ = 0;    // unread input: in_[next_, next_ + avail_)
  uint64_t raw_read_ = 0, size_ = 0;
  bool gzip_ = false, zinit_ = false, in_member_ = false, done_ = false;
  z_stream z_{};
};

}    // namespace bga

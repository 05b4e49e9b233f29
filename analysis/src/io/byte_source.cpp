// SPDX-License-Identifier: GPL-2.0-only
// Plain or gzip'ed file as a stream of bytes. See byte_source.h.
#include "io/byte_source.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/errors.h"

namespace bga {

namespace fs = std::filesystem;

ByteSource::ByteSource(const std::string &path, size_t inbuf) : path_(path)
{
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError("cannot open file " + path + ": is a directory");
  fp_.reset(std::fopen(path.c_str(), "rb"));
  if (!fp_) throw InputError("cannot open file " + path + ": " + std::strerror(errno));
  size_ = fs::file_size(path, ec);
  if (ec) size_ = 0;
  in_.resize(std::max<size_t>(inbuf, 64));
  refill();
  gzip_ = avail_ >= 2 && in_[next_] == 0x1f && in_[next_ + 1] == 0x8b;
  if (gzip_) {
    if (inflateInit2(&z_, 15 + 16) != Z_OK)
      throw InputError("file " + path + ": cannot initialise zlib");
    zinit_ = true;
  }
}

ByteSource::~ByteSource()
{
  if (zinit_) inflateEnd(&z_);
}

size_t ByteSource::read(char *dst, size_t n)
{
  if (done_ || n == 0) return 0;
  if (!gzip_) {
    size_t k = std::min(n, avail_);
    std::memcpy(dst, in_.data() + next_, k);
    next_ += k;
    avail_ -= k;
    if (k < n) {
      size_t r = std::fread(dst + k, 1, n - k, fp_.get());
      if (std::ferror(fp_.get()))
        throw InputError("file " + path_ + ": read error: " + std::strerror(errno));
      raw_read_ += r;
      k += r;
    }
    if (k == 0) done_ = true;
    return k;
  }
  size_t got = 0;
  while (got < n) {
    if (avail_ == 0 && !refill()) {
      if (in_member_)
        throw InputError("file " + path_ +
                         ": truncated gzip stream (unexpected end of file at byte " +
                         std::to_string(offset()) + ")");
      done_ = true;
      break;
    }
    if (!in_member_) {
      // a member boundary: another member, or trailing garbage
      if (avail_ < 2) refill();
      if (avail_ >= 2 && in_[next_] == 0x1f && in_[next_ + 1] == 0x8b) {
        inflateReset(&z_);
        in_member_ = true;
      } else {
        uint64_t rest = avail_ + (size_ > raw_read_ ? size_ - raw_read_ : 0);
        std::fprintf(stderr,
                     "bondgran-analyze: warning: ignoring %llu bytes of trailing garbage after the "
                     "gzip data "
                     "of file %s (at byte %llu)\n",
                     static_cast<unsigned long long>(rest), path_.c_str(),
                     static_cast<unsigned long long>(offset()));
        done_ = true;
        break;
      }
    }
    z_.next_in = in_.data() + next_;
    z_.avail_in = static_cast<uInt>(avail_);
    z_.next_out = reinterpret_cast<Bytef *>(dst + got);
    z_.avail_out = static_cast<uInt>(std::min<size_t>(n - got, size_t(1) << 30));
    const uInt before_out = z_.avail_out;
    int r = inflate(&z_, Z_NO_FLUSH);
    got += before_out - z_.avail_out;
    next_ = static_cast<size_t>(z_.next_in - in_.data());
    avail_ = z_.avail_in;
    if (r == Z_STREAM_END) {
      in_member_ = false;
    } else if (r == Z_BUF_ERROR && avail_ == 0) {
      continue;    // needs input
    } else if (r != Z_OK) {
      throw InputError("file " + path_ + ": corrupt gzip stream at byte " +
                       std::to_string(offset()) + " (" +
                       (z_.msg ? z_.msg : "zlib error " + std::to_string(r)) + ")");
    }
  }
  return got;
}

bool ByteSource::refill()
{
  if (next_ > 0) {
    std::memmove(in_.data(), in_.data() + next_, avail_);
    next_ = 0;
  }
  size_t r = std::fread(in_.data() + avail_, 1, in_.size() - avail_, fp_.get());
  if (std::ferror(fp_.get()))
    throw InputError("file " + path_ + ": read error: " + std::strerror(errno));
  raw_read_ += r;
  avail_ += r;
  return r > 0;
}

}    // namespace bga

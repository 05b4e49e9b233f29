// SPDX-License-Identifier: GPL-2.0-only
// Streaming LAMMPS dump reader (text, .gz, binary). See dump_reader.h.
//
// Every file is read through one byte source (ByteSource): plain files as they are,
// gzip files (magic 1f 8b) through zlib's inflate, member after member; bytes after the
// last complete member that do not start another member are trailing garbage (a
// warning on stderr, the data before them are used). Text is parsed from a buffer with
// std::from_chars (no iostreams); lines are capped (set_max_line_bytes).
#include "dump_reader.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string_view>
#include <system_error>

#include "errors.h"
#include "memory_util.h"

namespace bga {

namespace fs = std::filesystem;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool ends_with(const std::string& s, const char* suf) {
  size_t n = std::strlen(suf);
  return s.size() >= n && s.compare(s.size() - n, n, suf) == 0;
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0, n = s.size();
  while (i < n) {
    while (i < n && is_space(s[i])) ++i;
    size_t j = i;
    while (j < n && !is_space(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string printable(std::string_view s, size_t maxlen = 60) {
  std::string out;
  for (char c : s.substr(0, maxlen)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > maxlen) out += "...";
  return out;
}

// Parses a double at p (after optional blanks); returns pointer past it or nullptr.
inline const char* parse_double(const char* p, const char* e, double& v) {
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec == std::errc::result_out_of_range) {
    // denormal/overflow: fall back to strtod semantics (inf / 0) on a copy
    std::string tmp(p, static_cast<size_t>(r.ptr - p));
    v = std::strtod(tmp.c_str(), nullptr);
    return r.ptr;
  }
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

bool parse_int64(std::string_view s, int64_t& v) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

const char* bflag_char(int b) {
  switch (b) {
    case 0: return "p";
    case 1: return "f";
    case 2: return "s";
    case 3: return "m";
    default: return nullptr;
  }
}

// triclinic dumps give the bounding box; recover lo/hi of the parallelepiped
void unbound_triclinic(Box& b) {
  double xy = b.xy, xz = b.xz, yz = b.yz;
  double xmin = std::min({0.0, xy, xz, xy + xz}), xmax = std::max({0.0, xy, xz, xy + xz});
  b.lo[0] -= xmin;
  b.hi[0] -= xmax;
  b.lo[1] -= std::min(0.0, yz);
  b.hi[1] -= std::max(0.0, yz);
}

// Integer columns the commands use: they must hold integers in the int32 range (a NaN
// or 1e300 image flag or type is an error, not INT_MIN).
bool is_int_name(const std::string& c) {
  return c == "type" || c == "ix" || c == "iy" || c == "iz" || c == "mol" || c == "valid";
}
inline bool is_int32_value(double v) { return v == std::floor(v) && v >= -2147483648.0 && v <= 2147483647.0; }

bool is_coord_name(const std::string& c) {
  static const char* names[] = {"x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "xsu", "ysu", "zsu"};
  for (const char* n : names)
    if (c == n) return true;
  return false;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

// Plain or gzip'ed file as a stream of bytes (see the header comment).
class ByteSource {
 public:
  // inbuf: size of the compressed-input buffer (small for peeking at a file's head)
  explicit ByteSource(const std::string& path, size_t inbuf = size_t(1) << 20) : path_(path) {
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
      if (inflateInit2(&z_, 15 + 16) != Z_OK) throw InputError("file " + path + ": cannot initialise zlib");
      zinit_ = true;
    }
  }
  ~ByteSource() {
    if (zinit_) inflateEnd(&z_);
  }
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;
  bool gzip() const { return gzip_; }
  // bytes of the file consumed so far (compressed bytes for gzip)
  uint64_t offset() const { return raw_read_ - avail_; }

  // Reads up to n bytes; 0 at the end. Throws InputError on a read error or a
  // corrupt / truncated gzip member.
  size_t read(char* dst, size_t n) {
    if (done_ || n == 0) return 0;
    if (!gzip_) {
      size_t k = std::min(n, avail_);
      std::memcpy(dst, in_.data() + next_, k);
      next_ += k;
      avail_ -= k;
      if (k < n) {
        size_t r = std::fread(dst + k, 1, n - k, fp_.get());
        if (std::ferror(fp_.get())) throw InputError("file " + path_ + ": read error: " + std::strerror(errno));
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
          throw InputError("file " + path_ + ": truncated gzip stream (unexpected end of file at byte " +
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
                       "bondgran-analyze: warning: ignoring %llu bytes of trailing garbage after the gzip data "
                       "of file %s (at byte %llu)\n",
                       static_cast<unsigned long long>(rest), path_.c_str(),
                       static_cast<unsigned long long>(offset()));
          done_ = true;
          break;
        }
      }
      z_.next_in = in_.data() + next_;
      z_.avail_in = static_cast<uInt>(avail_);
      z_.next_out = reinterpret_cast<Bytef*>(dst + got);
      z_.avail_out = static_cast<uInt>(std::min<size_t>(n - got, size_t(1) << 30));
      const uInt before_out = z_.avail_out;
      int r = inflate(&z_, Z_NO_FLUSH);
      got += before_out - z_.avail_out;
      next_ = static_cast<size_t>(z_.next_in - in_.data());
      avail_ = z_.avail_in;
      if (r == Z_STREAM_END) {
        in_member_ = false;
      } else if (r == Z_BUF_ERROR && avail_ == 0) {
        continue;  // needs input
      } else if (r != Z_OK) {
        throw InputError("file " + path_ + ": corrupt gzip stream at byte " + std::to_string(offset()) + " (" +
                         (z_.msg ? z_.msg : "zlib error " + std::to_string(r)) + ")");
      }
    }
    return got;
  }

 private:
  // Moves the unread input to the front and reads more; false if nothing was added.
  bool refill() {
    if (next_ > 0) {
      std::memmove(in_.data(), in_.data() + next_, avail_);
      next_ = 0;
    }
    size_t r = std::fread(in_.data() + avail_, 1, in_.size() - avail_, fp_.get());
    if (std::ferror(fp_.get())) throw InputError("file " + path_ + ": read error: " + std::strerror(errno));
    raw_read_ += r;
    avail_ += r;
    return r > 0;
  }

  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> fp_;
  std::vector<unsigned char> in_;
  size_t next_ = 0, avail_ = 0;  // unread input: in_[next_, next_ + avail_)
  uint64_t raw_read_ = 0, size_ = 0;
  bool gzip_ = false, zinit_ = false, in_member_ = false, done_ = false;
  z_stream z_{};
};

}  // namespace

// ----------------------------------------------------------------------- Frame

int Frame::col(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::string Frame::where() const {
  return "file " + source + ", frame " + std::to_string(index) + " (step " + std::to_string(step) + ")";
}

std::string Frame::row_where(size_t row) const {
  size_t r = row < row_index.size() ? row_index[row] : row;
  return where() + (binary ? ", row " + std::to_string(r) : ", line " + std::to_string(first_row_line + r));
}

namespace {
// Names the first non-finite coordinate of row i (computed from the columns c, the
// image flags im if used, and the box).
[[noreturn]] void bad_position(const Frame& f, size_t i, const double* p, const int c[3], const int* im) {
  int k = 0;
  while (k < 2 && std::isfinite(p[k])) ++k;
  std::string cols = f.columns[c[k]];
  if (im) cols += " and the image flags " + f.columns[im[0]] + " " + f.columns[im[1]] + " " + f.columns[im[2]];
  char v[40];
  std::snprintf(v, sizeof v, "%g", p[k]);
  throw InputError(f.row_where(i) + ": non-finite coordinate " + std::string(1, "xyz"[k]) + " = " + v +
                   " computed from column " + cols + " (atom " + std::to_string(f.id[i]) + ")");
}
}  // namespace

std::vector<double> Frame::positions() const {
  const size_t n = id.size(), nc = columns.size();
  const double lx = box.hi[0] - box.lo[0], ly = box.hi[1] - box.lo[1], lz = box.hi[2] - box.lo[2];
  const double xy = box.xy, xz = box.xz, yz = box.yz;
  std::vector<double> p(3 * n);
  auto triplet = [&](const char* a, const char* b, const char* c, int out[3]) {
    out[0] = col(a);
    out[1] = col(b);
    out[2] = col(c);
    return out[0] >= 0 && out[1] >= 0 && out[2] >= 0;
  };
  int c[3], im[3];
  bool have_image = triplet("ix", "iy", "iz", im);
  if (triplet("xu", "yu", "zu", c)) {
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) p[3 * i + k] = data[i * nc + c[k]];
    // (raw coordinates are checked finite by the reader)
  } else if (triplet("x", "y", "z", c)) {
    for (size_t i = 0; i < n; ++i) {
      const double* r = &data[i * nc];
      double x = r[c[0]], y = r[c[1]], z = r[c[2]];
      if (have_image) {
        double ix = r[im[0]], iy = r[im[1]], iz = r[im[2]];
        x += ix * lx + iy * xy + iz * xz;
        y += iy * ly + iz * yz;
        z += iz * lz;
      }
      p[3 * i] = x;
      p[3 * i + 1] = y;
      p[3 * i + 2] = z;
      // one test per row: the sum of finite values is finite unless it overflows
      if (!std::isfinite(x + y + z) && !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)))
        bad_position(*this, i, &p[3 * i], c, have_image ? im : nullptr);
    }
  } else {
    bool unwrapped = triplet("xsu", "ysu", "zsu", c);
    if (!unwrapped && !triplet("xs", "ys", "zs", c))
      throw InputError(where() + ": missing coordinate columns (need x y z, xu yu zu, xs ys zs or xsu ysu zsu)");
    for (size_t i = 0; i < n; ++i) {
      const double* r = &data[i * nc];
      double s0 = r[c[0]], s1 = r[c[1]], s2 = r[c[2]];
      if (!unwrapped && have_image) {
        s0 += r[im[0]];
        s1 += r[im[1]];
        s2 += r[im[2]];
      }
      double* q = &p[3 * i];
      q[0] = box.lo[0] + s0 * lx + s1 * xy + s2 * xz;
      q[1] = box.lo[1] + s1 * ly + s2 * yz;
      q[2] = box.lo[2] + s2 * lz;
      if (!std::isfinite(q[0] + q[1] + q[2]) && !(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2])))
        bad_position(*this, i, q, c, !unwrapped && have_image ? im : nullptr);
    }
  }
  return p;
}

// ---------------------------------------------------------------------- Source

struct DumpReader::Source {
  std::string path;
  bool binary = false;
  ByteSource bytes;
  size_t max_line = kDefaultMaxLineBytes;
  const Frame* cur = nullptr;  // frame being read (for the step in error messages)
  std::vector<char> buf;
  size_t pos = 0, end = 0;
  bool eof = false;
  uint64_t consumed = 0;  // bytes consumed before buf[0]
  size_t line = 0;        // number of the last line returned
  size_t last_start = 0;
  size_t frame_index = 0;
  std::vector<double> scratch;
  std::vector<double> rowbuf;
  std::vector<int64_t> ids_raw;
  std::vector<size_t> perm;

  uint64_t file_bytes = 0;
  bool gzipped = false;
  // Upper bound of the rows the rest of the input can hold (to cap reservations made
  // from header counts, which may be corrupt): >= 2 bytes per text value, 8 per binary
  // value, and a generous 1:64 ratio for gzip.
  size_t max_rows(size_t nc) const {
    uint64_t bytes = file_bytes * (gzipped ? 64 : 1) + 4096;
    return static_cast<size_t>(bytes / ((binary ? 8 : 2) * std::max<size_t>(nc, 1))) + 1;
  }

  Source(const std::string& p, size_t max_line_bytes) : path(p), bytes(p), max_line(max_line_bytes) {
    std::error_code fec;
    file_bytes = fs::file_size(p, fec);
    if (fec) file_bytes = 0;
    gzipped = bytes.gzip();
    // 4 MB buffer for big files; small files (series, tests, fuzzing) get less
    uint64_t want = gzipped ? file_bytes * 8 : file_bytes + 16;
    buf.resize(static_cast<size_t>(std::clamp<uint64_t>(want, 4096, uint64_t(4) << 20)));
    std::string base = ends_with(p, ".gz") ? p.substr(0, p.size() - 3) : p;
    binary = ends_with(base, ".bin");
    if (!binary) {
      // sniff the magic header of a binary dump written without the .bin suffix
      fill();
      if (end - pos >= 18) {
        int64_t m;
        std::memcpy(&m, buf.data() + pos, 8);
        if (m == -10 && std::memcmp(buf.data() + pos + 8, "DUMPCUSTOM", 10) == 0) binary = true;
        if (m == -8 && std::memcmp(buf.data() + pos + 8, "DUMPATOM", 8) == 0) binary = true;
      }
    }
  }

  uint64_t compressed_offset() const { return bytes.offset(); }

  // Reads more bytes into the buffer (after compacting). Returns bytes added.
  size_t fill() {
    if (eof) return 0;
    if (pos > 0) {
      std::memmove(buf.data(), buf.data() + pos, end - pos);
      consumed += pos;
      end -= pos;
      last_start = last_start >= pos ? last_start - pos : 0;
      pos = 0;
    }
    if (end == buf.size()) buf.resize(buf.size() * 2);
    size_t got = bytes.read(buf.data() + end, buf.size() - end);
    if (got == 0) eof = true;
    end += got;
    return got;
  }

  bool last_unterminated = false;  // the last line returned had no '\n' (end of file)
  bool getline(std::string_view& out) {
    last_unterminated = false;
    for (;;) {
      const char* b = buf.data() + pos;
      const void* nl = std::memchr(b, '\n', end - pos);
      if (nl) {
        const char* e = static_cast<const char*>(nl);
        size_t len = static_cast<size_t>(e - b);
        if (len > 0 && b[len - 1] == '\r') --len;
        out = std::string_view(b, len);
        last_start = pos;
        pos = static_cast<size_t>(e - buf.data()) + 1;
        ++line;
        return true;
      }
      if (end - pos > max_line) {
        ++line;
        fail(*cur, "line longer than " + std::to_string(max_line) +
                       " bytes (corrupt file? raise the limit with --max-line-bytes)");
      }
      if (eof || fill() == 0) {
        if (pos < end) {
          last_unterminated = true;
          out = std::string_view(buf.data() + pos, end - pos);
          last_start = pos;
          pos = end;
          ++line;
          return true;
        }
        return false;
      }
    }
  }
  void unget() {
    pos = last_start;
    --line;
  }

  // binary: exact read of n bytes; false if nothing at all was available (clean EOF
  // only allowed when allow_eof), throws on a partial read.
  bool read_exact(void* dst, size_t n, bool allow_eof, const std::string& ctx) {
    char* d = static_cast<char*>(dst);
    size_t done = 0;
    while (done < n) {
      if (pos == end && fill() == 0) {
        if (done == 0 && allow_eof) return false;
        throw InputError(ctx + ": truncated binary dump (unexpected end of file at byte " +
                         std::to_string(offset()) + ")");
      }
      size_t k = std::min(n - done, end - pos);
      std::memcpy(d + done, buf.data() + pos, k);
      pos += k;
      done += k;
    }
    return true;
  }
  uint64_t offset() const { return consumed + pos; }

  [[noreturn]] void fail(const Frame& f, const std::string& msg) const {
    std::string s = "file " + path + ", frame " + std::to_string(frame_index);
    if (f.step != std::numeric_limits<int64_t>::min()) s += " (step " + std::to_string(f.step) + ")";
    if (binary) s += ", byte " + std::to_string(offset());
    else s += ", line " + std::to_string(line);
    throw InputError(s + ": " + msg);
  }

  bool next_text(Frame& f);
  bool next_binary(Frame& f, const std::vector<std::string>& default_cols);
  void finish_rows(Frame& f, size_t first_row_line);
};

// Sorts the rows held in ids_raw/scratch by id into f.id/f.data; rejects duplicates.
void DumpReader::Source::finish_rows(Frame& f, size_t first_row_line) {
  const size_t n = ids_raw.size(), nc = f.columns.size();
  bool sorted = true;
  for (size_t i = 1; i < n && sorted; ++i) sorted = ids_raw[i - 1] < ids_raw[i];
  f.binary = binary;
  f.first_row_line = first_row_line;
  f.row_index.clear();
  if (sorted) {
    f.id.swap(ids_raw);
    f.data.swap(scratch);
    return;
  }
  auto dup = [&](size_t a, size_t b) {
    if (a > b) std::swap(a, b);
    std::string where = binary ? "rows " + std::to_string(a) + " and " + std::to_string(b)
                               : "lines " + std::to_string(first_row_line + a) + " and " +
                                     std::to_string(first_row_line + b);
    line = first_row_line + b;
    fail(f, "duplicate atom id " + std::to_string(ids_raw[a]) + " (" + where + ")");
  };
  int64_t mn = *std::min_element(ids_raw.begin(), ids_raw.end());
  int64_t mx = *std::max_element(ids_raw.begin(), ids_raw.end());
  perm.clear();
  if (static_cast<uint64_t>(mx - mn) < 4 * static_cast<uint64_t>(n) + 16) {
    // dense ids: place rows by id
    const size_t range = static_cast<size_t>(mx - mn) + 1;
    std::vector<size_t> slot(range, SIZE_MAX);
    for (size_t i = 0; i < n; ++i) {
      size_t s = static_cast<size_t>(ids_raw[i] - mn);
      if (slot[s] != SIZE_MAX) dup(slot[s], i);
      slot[s] = i;
    }
    perm.reserve(n);
    for (size_t s = 0; s < range; ++s)
      if (slot[s] != SIZE_MAX) perm.push_back(slot[s]);
  } else {
    perm.resize(n);
    for (size_t i = 0; i < n; ++i) perm[i] = i;
    std::sort(perm.begin(), perm.end(), [&](size_t a, size_t b) { return ids_raw[a] < ids_raw[b]; });
    for (size_t i = 1; i < n; ++i)
      if (ids_raw[perm[i - 1]] == ids_raw[perm[i]]) dup(perm[i - 1], perm[i]);
  }
  reserve_big(f.id, n);
  reserve_big(f.data, n * nc);
  f.id.resize(n);
  f.data.resize(n * nc);
  for (size_t i = 0; i < n; ++i) {
    size_t r = perm[i];
    f.id[i] = ids_raw[r];
    std::memcpy(&f.data[i * nc], &scratch[r * nc], nc * sizeof(double));
  }
  f.row_index.swap(perm);  // (perm gets the previous frame's vector back: no allocation)
}

bool DumpReader::Source::next_text(Frame& f) {
  std::string_view ln;
  cur = &f;
  f.step = std::numeric_limits<int64_t>::min();
  do {
    if (!getline(ln)) return false;
  } while (trim(ln).empty());
  f.source = path;
  f.index = frame_index;
  f.line = line;
  f.box = Box();
  f.columns.clear();
  bool have_step = false, have_box = false;
  int64_t natoms = -1;
  for (;;) {
    std::string_view t = trim(ln);
    if (t.substr(0, 5) != "ITEM:") fail(f, "expected an 'ITEM:' line, found '" + printable(t) + "'");
    std::string_view item = trim(t.substr(5));
    if (item == "TIMESTEP") {
      if (!getline(ln) || !parse_int64(ln, f.step)) fail(f, "bad or missing TIMESTEP value");
      have_step = true;
    } else if (item == "NUMBER OF ATOMS") {
      if (!getline(ln) || !parse_int64(ln, natoms) || natoms < 0)
        fail(f, "bad or missing NUMBER OF ATOMS value");
    } else if (item.substr(0, 10) == "BOX BOUNDS") {
      auto tok = split_ws(item.substr(10));
      std::vector<std::string_view> flags;
      for (auto s : tok) {
        if (s == "xy" || s == "xz" || s == "yz") f.box.triclinic = true;
        else flags.push_back(s);
      }
      if (!flags.empty() && flags.size() != 3) fail(f, "BOX BOUNDS needs 3 boundary flags");
      for (size_t k = 0; k < flags.size(); ++k) f.box.bflags[k] = std::string(flags[k]);
      double tilt[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        if (!getline(ln)) fail(f, "truncated BOX BOUNDS");
        auto v = split_ws(ln);
        size_t need = f.box.triclinic ? 3 : 2;
        if (v.size() != need) fail(f, "BOX BOUNDS line needs " + std::to_string(need) + " numbers");
        double d[3];
        for (size_t j = 0; j < need; ++j) {
          const char* e = v[j].data() + v[j].size();
          const char* p = parse_double(v[j].data(), e, d[j]);
          if (p != e || !std::isfinite(d[j])) fail(f, "bad number '" + printable(v[j]) + "' in BOX BOUNDS");
        }
        f.box.lo[k] = d[0];
        f.box.hi[k] = d[1];
        if (f.box.triclinic) tilt[k] = d[2];
      }
      if (f.box.triclinic) {
        f.box.xy = tilt[0];
        f.box.xz = tilt[1];
        f.box.yz = tilt[2];
        unbound_triclinic(f.box);
      }
      have_box = true;
    } else if (item.substr(0, 5) == "ATOMS") {
      for (auto s : split_ws(item.substr(5))) f.columns.emplace_back(s);
      break;
    } else {
      // UNITS, TIME or any other section: skip its value lines
      while (getline(ln)) {
        if (trim(ln).substr(0, 5) == "ITEM:") {
          unget();
          break;
        }
      }
    }
    if (!getline(ln)) fail(f, "truncated frame header (end of file before ITEM: ATOMS)");
  }
  if (!have_step) fail(f, "frame without ITEM: TIMESTEP");
  if (natoms < 0) fail(f, "frame without ITEM: NUMBER OF ATOMS");
  if (!have_box) fail(f, "frame without ITEM: BOX BOUNDS");
  const size_t nc = f.columns.size();
  if (nc == 0) fail(f, "ITEM: ATOMS without column names");
  int cid = f.col("id");
  if (cid < 0) fail(f, "missing column 'id'");
  for (size_t i = 0; i < nc; ++i)
    for (size_t j = i + 1; j < nc; ++j)
      if (f.columns[i] == f.columns[j]) fail(f, "duplicate column '" + f.columns[i] + "'");
  // per column: 1 coordinate (must be finite), 2 integer column (int32 range)
  std::vector<char> coord(nc, 0);
  for (size_t i = 0; i < nc; ++i) coord[i] = is_coord_name(f.columns[i]) ? 1 : is_int_name(f.columns[i]) ? 2 : 0;

  const size_t n = static_cast<size_t>(natoms);
  const size_t first_row_line = line + 1;
  // rows are appended to reserved storage: no zero-filling of the big arrays
  ids_raw.clear();
  scratch.clear();
  const size_t cap = std::min(n, max_rows(nc));
  reserve_big(ids_raw, cap);
  reserve_big(scratch, cap * nc);
  rowbuf.resize(nc);
  double* out = rowbuf.data();
  for (size_t r = 0; r < n; ++r) {
    if (!getline(ln))
      fail(f, "truncated frame: expected " + std::to_string(n) + " atoms, got " + std::to_string(r));
    if (last_unterminated)
      fail(f, "truncated atom row at end of file (no newline): expected " + std::to_string(n) + " atoms");
    const char* p = ln.data();
    const char* e = p + ln.size();
    for (size_t c = 0; c < nc; ++c) {
      while (p < e && is_space(*p)) ++p;
      if (p == e) {
        if (c == 0 && ln.substr(0, 5) == "ITEM:")
          fail(f, "truncated frame: expected " + std::to_string(n) + " atoms, got " + std::to_string(r));
        fail(f, "atom row has " + std::to_string(c) + " values, expected " + std::to_string(nc));
      }
      const char* q;
      if (static_cast<int>(c) == cid) {
        int64_t v;
        auto res = std::from_chars(p, e, v);
        q = res.ec == std::errc() ? res.ptr : nullptr;
        if (q && q < e && !is_space(*q)) {
          // "12.0"-style ids are accepted if integral
          double d;
          q = parse_double(p, e, d);
          if (q && d == std::floor(d) && std::fabs(d) < 9e15) v = static_cast<int64_t>(d);
          else q = nullptr;
        }
        ids_raw.push_back(v);
        out[c] = static_cast<double>(v);
      } else {
        q = parse_double(p, e, out[c]);
        if (q && coord[c]) {
          if (coord[c] == 1 && !std::isfinite(out[c]))
            fail(f, "non-finite coordinate '" + printable(std::string_view(p, q - p)) + "' in column " +
                        f.columns[c]);
          if (coord[c] == 2 && !is_int32_value(out[c]))
            fail(f, "bad integer '" + printable(std::string_view(p, q - p)) + "' in column " + f.columns[c] +
                        " (must be an integer in [-2147483648, 2147483647])");
        }
      }
      if (!q || (q < e && !is_space(*q))) {
        const char* te = p;
        while (te < e && !is_space(*te)) ++te;
        fail(f, "bad number '" + printable(std::string_view(p, te - p)) + "' in column " + f.columns[c]);
      }
      p = q;
    }
    while (p < e && is_space(*p)) ++p;
    if (p != e) fail(f, "atom row has more than " + std::to_string(nc) + " values");
    scratch.insert(scratch.end(), out, out + nc);
  }
  finish_rows(f, first_row_line);
  ++frame_index;
  return true;
}

bool DumpReader::Source::next_binary(Frame& f, const std::vector<std::string>& default_cols) {
  cur = &f;
  f.step = std::numeric_limits<int64_t>::min();
  f.source = path;
  f.index = frame_index;
  f.line = offset();
  f.box = Box();
  f.columns.clear();
  std::string ctx = "file " + path + ", frame " + std::to_string(frame_index);
  int64_t first;
  if (!read_exact(&first, 8, true, ctx)) return false;
  int revision = 0;
  if (first < 0) {
    if (first < -64) fail(f, "bad binary header (magic string length " + std::to_string(-first) + ")");
    std::string magic(static_cast<size_t>(-first), '\0');
    read_exact(magic.data(), magic.size(), false, ctx);
    if (magic != "DUMPCUSTOM" && magic != "DUMPATOM")
      fail(f, "wrong magic string '" + printable(magic) + "' (expected DUMPCUSTOM)");
    int endian = 0;
    read_exact(&endian, 4, false, ctx);
    if (endian != 1) fail(f, "unsupported byte order in binary dump (endian flag " + std::to_string(endian) + ")");
    read_exact(&revision, 4, false, ctx);
    if (revision < 1 || revision > 2) fail(f, "unknown binary dump revision " + std::to_string(revision));
    read_exact(&f.step, 8, false, ctx);
  } else {
    f.step = first;
  }
  int64_t natoms;
  read_exact(&natoms, 8, false, ctx);
  if (natoms < 0 || natoms > (int64_t(1) << 40)) fail(f, "bad number of atoms " + std::to_string(natoms));
  int tri;
  read_exact(&tri, 4, false, ctx);
  if (tri != 0 && tri != 1) fail(f, "bad triclinic flag " + std::to_string(tri));
  int bnd[6];
  read_exact(bnd, sizeof bnd, false, ctx);
  for (int k = 0; k < 3; ++k) {
    const char* a = bflag_char(bnd[2 * k]);
    const char* b = bflag_char(bnd[2 * k + 1]);
    if (!a || !b) fail(f, "bad boundary flags in binary header");
    f.box.bflags[k] = std::string(a) + b;
  }
  double bx[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  read_exact(bx, (tri ? 9 : 6) * sizeof(double), false, ctx);
  for (int k = 0; k < (tri ? 9 : 6); ++k)
    if (!std::isfinite(bx[k])) fail(f, "non-finite box bounds");
  for (int k = 0; k < 3; ++k) {
    f.box.lo[k] = bx[2 * k];
    f.box.hi[k] = bx[2 * k + 1];
  }
  if (tri) {
    f.box.triclinic = true;
    f.box.xy = bx[6];
    f.box.xz = bx[7];
    f.box.yz = bx[8];
    unbound_triclinic(f.box);
  }
  int size_one;
  read_exact(&size_one, 4, false, ctx);
  if (size_one <= 0 || size_one > 4096) fail(f, "bad number of columns " + std::to_string(size_one));
  if (revision >= 2) {
    int len;
    read_exact(&len, 4, false, ctx);
    if (len < 0 || len > 4096) fail(f, "bad unit style length");
    std::string units(static_cast<size_t>(len), '\0');
    read_exact(units.data(), units.size(), false, ctx);
    char tflag;
    read_exact(&tflag, 1, false, ctx);
    if (tflag) {
      double t;
      read_exact(&t, 8, false, ctx);
    }
    read_exact(&len, 4, false, ctx);
    if (len < 0 || len > 65536) fail(f, "bad column string length");
    std::string cols(static_cast<size_t>(len), '\0');
    read_exact(cols.data(), cols.size(), false, ctx);
    for (auto s : split_ws(cols)) f.columns.emplace_back(s);
    if (f.columns.size() != static_cast<size_t>(size_one))
      fail(f, "binary header lists " + std::to_string(f.columns.size()) + " column names for " +
                  std::to_string(size_one) + " columns");
  } else if (!default_cols.empty()) {
    if (default_cols.size() != static_cast<size_t>(size_one))
      fail(f, "given column names do not match the " + std::to_string(size_one) + " columns of the file");
    f.columns = default_cols;
  } else if (size_one == 5) {
    f.columns = {"id", "type", "xs", "ys", "zs"};
  } else if (size_one == 8) {
    f.columns = {"id", "type", "xs", "ys", "zs", "ix", "iy", "iz"};
  } else {
    fail(f, "binary dump without column names (old revision) and " + std::to_string(size_one) +
                " columns: column names must be given");
  }
  int cid = f.col("id");
  if (cid < 0) fail(f, "missing column 'id'");
  int nchunk;
  read_exact(&nchunk, 4, false, ctx);
  if (nchunk < 0 || nchunk > (1 << 24)) fail(f, "bad chunk count " + std::to_string(nchunk));
  const size_t nc = static_cast<size_t>(size_one), n = static_cast<size_t>(natoms);
  reserve_big(scratch, std::min(n, max_rows(nc)) * nc);
  scratch.clear();
  size_t rows = 0;
  for (int ch = 0; ch < nchunk; ++ch) {
    int m;
    read_exact(&m, 4, false, ctx);
    if (m < 0 || m % size_one != 0 || rows + static_cast<size_t>(m) / nc > n)
      fail(f, "bad chunk size " + std::to_string(m) + " in chunk " + std::to_string(ch));
    // grow with the data actually read (a corrupt size cannot allocate ahead)
    size_t left = static_cast<size_t>(m);
    while (left > 0) {
      size_t k = std::min<size_t>(left, size_t(1) << 20);
      size_t at = scratch.size();
      scratch.resize(at + k);
      read_exact(scratch.data() + at, k * sizeof(double), false, ctx);
      left -= k;
    }
    rows += static_cast<size_t>(m) / nc;
  }
  if (rows != n)
    fail(f, "truncated frame: expected " + std::to_string(n) + " atoms, got " + std::to_string(rows));
  reserve_big(ids_raw, n);  // n rows were read: bounded by the data
  ids_raw.resize(n);
  std::vector<char> coord(nc, 0);
  for (size_t i = 0; i < nc; ++i) coord[i] = is_coord_name(f.columns[i]) ? 1 : is_int_name(f.columns[i]) ? 2 : 0;
  for (size_t r = 0; r < n; ++r) {
    double d = scratch[r * nc + cid];
    if (!(d == std::floor(d)) || std::fabs(d) > 9e15) fail(f, "non-integer atom id in row " + std::to_string(r));
    ids_raw[r] = static_cast<int64_t>(d);
    for (size_t c = 0; c < nc; ++c) {
      if (coord[c] == 1 && !std::isfinite(scratch[r * nc + c]))
        fail(f, "non-finite coordinate in column " + f.columns[c] + " of row " + std::to_string(r));
      if (coord[c] == 2 && !is_int32_value(scratch[r * nc + c]))
        fail(f, "bad integer in column " + f.columns[c] + " of row " + std::to_string(r) +
                    " (must be an integer in [-2147483648, 2147483647])");
    }
  }
  finish_rows(f, 0);
  ++frame_index;
  return true;
}

// ------------------------------------------------------------------ DumpReader

std::vector<std::string> expand_dump_paths(const std::vector<std::string>& in) {
  std::vector<std::string> out;
  for (const auto& p : in) {
    fs::path path(p);
    std::string name = path.filename().string();
    size_t star = name.find('*');
    if (star == std::string::npos) {
      std::error_code ec;
      if (fs::is_directory(path, ec)) throw InputError("cannot open file " + p + ": is a directory");
      if (!fs::is_regular_file(path, ec)) throw InputError("cannot open file " + p + ": no such file");
      out.push_back(p);
      continue;
    }
    if (path.parent_path().string().find('*') != std::string::npos)
      throw InputError("pattern " + p + ": '*' is only allowed in the file name");
    if (name.find('*', star + 1) != std::string::npos)
      throw InputError("pattern " + p + ": only one '*' is allowed");
    std::string pre = name.substr(0, star), suf = name.substr(star + 1);
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    std::vector<std::pair<std::string, std::string>> hits;  // (middle, path)
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      std::string fn = it->path().filename().string();
      if (fn.size() < pre.size() + suf.size()) continue;
      if (fn.compare(0, pre.size(), pre) != 0) continue;
      if (fn.compare(fn.size() - suf.size(), suf.size(), suf) != 0) continue;
      std::string mid = fn.substr(pre.size(), fn.size() - pre.size() - suf.size());
      if (!it->is_regular_file()) continue;
      std::string full = path.parent_path().empty() ? fn : (path.parent_path() / fn).string();
      hits.emplace_back(mid, full);
    }
    if (hits.empty()) throw InputError("pattern " + p + " matches no file");
    bool numeric = std::all_of(hits.begin(), hits.end(), [](const auto& h) {
      return !h.first.empty() && h.first.size() < 19 &&
             std::all_of(h.first.begin(), h.first.end(), [](char c) { return c >= '0' && c <= '9'; });
    });
    std::sort(hits.begin(), hits.end(), [&](const auto& a, const auto& b) {
      if (numeric) return std::stoll(a.first) < std::stoll(b.first);
      return a.first < b.first;
    });
    for (auto& h : hits) out.push_back(h.second);
  }
  return out;
}

DumpReader::DumpReader(const std::vector<std::string>& paths, bool quiet) : quiet_(quiet) {
  if (paths.empty()) throw InputError("no dump file given");
  files_ = expand_dump_paths(paths);
  for (const auto& f : files_) {
    std::error_code ec;
    uint64_t s = fs::file_size(f, ec);
    sizes_.push_back(ec ? 0 : s);
    total_bytes_ += sizes_.back();
  }
  t_start_ = t_last_report_ = now_s();
}

DumpReader::~DumpReader() = default;

bool DumpReader::open_next_file() {
  if (src_) {
    done_bytes_ += sizes_[file_idx_ - 1];
    src_.reset();
  }
  if (file_idx_ >= files_.size()) return false;
  src_ = std::make_unique<Source>(files_[file_idx_], max_line_);
  ++file_idx_;
  return true;
}

void DumpReader::report_progress(bool final) {
  if (quiet_) return;
  double t = now_s();
  if (!final && (frames_read_ < 2 || t - t_last_report_ < 1.0)) return;
  if (final && t_last_report_ == t_start_) return;  // nothing was printed: stay silent
  t_last_report_ = t;
  double el = t - t_start_;
  double rate = el > 0 ? frames_read_ / el : 0;
  uint64_t done = done_bytes_ + (src_ ? src_->compressed_offset() : 0);
  double frac = total_bytes_ > 0 ? std::min(1.0, double(done) / double(total_bytes_)) : 0;
  if (final) {
    std::fprintf(stderr, "[read] %zu frames in %.1f s (%.2f frames/s)\n", frames_read_, el, rate);
    return;
  }
  double eta = frac > 0 ? el * (1 - frac) / frac : 0;
  int e = static_cast<int>(eta + 0.5);
  std::fprintf(stderr, "[read] %zu frames, %.2f frames/s, %.0f%% of input, ETA %d:%02d:%02d\n",
               frames_read_, rate, 100 * frac, e / 3600, (e / 60) % 60, e % 60);
}

bool DumpReader::next(Frame& f) {
  for (;;) {
    if (!src_ && !open_next_file()) {
      report_progress(true);
      return false;
    }
    bool ok = src_->binary ? src_->next_binary(f, bin_columns_) : src_->next_text(f);
    if (ok) {
      if (increasing_) {
        if (have_prev_ && f.step <= prev_step_)
          throw InputError(f.where() + ": frames out of time order: step " + std::to_string(f.step) +
                           " comes after step " + std::to_string(prev_step_) + " (" + prev_where_ +
                           "); give the dumps in time order, or --any-order to use them as given");
        have_prev_ = true;
        prev_step_ = f.step;
        prev_where_ = f.where();
      }
      ++frames_read_;
      report_progress(false);
      return true;
    }
    if (src_->frame_index == 0) throw InputError("file " + src_->path + ": no frame in file (empty?)");
    if (!open_next_file()) {
      report_progress(true);
      return false;
    }
  }
}

bool peek_first_step(const std::string& path, int64_t& step) {
  try {
    ByteSource b(path, 16384);  // reads at most a few blocks of the file
    char head[4096];
    size_t n = 0, k;
    while (n < sizeof head && (k = b.read(head + n, sizeof head - n)) > 0) n += k;
    if (n >= 8) {
      int64_t first;
      std::memcpy(&first, head, 8);
      bool magic = (first == -10 && n >= 18 && std::memcmp(head + 8, "DUMPCUSTOM", 10) == 0) ||
                   (first == -8 && n >= 16 && std::memcmp(head + 8, "DUMPATOM", 8) == 0);
      if (magic) {  // magic, endian flag, revision, step
        size_t at = 8 + static_cast<size_t>(-first) + 8;
        if (n < at + 8) return false;
        std::memcpy(&step, head + at, 8);
        return true;
      }
    }
    std::string base = ends_with(path, ".gz") ? path.substr(0, path.size() - 3) : path;
    if (ends_with(base, ".bin")) {  // old binary format: the step comes first
      if (n < 8) return false;
      std::memcpy(&step, head, 8);
      return true;
    }
    std::string_view t(head, n);
    size_t at = t.find("ITEM: TIMESTEP");
    if (at == std::string_view::npos || trim(t.substr(0, at)).size() > 0) return false;
    size_t b0 = t.find('\n', at);
    if (b0 == std::string_view::npos) return false;
    size_t b1 = t.find('\n', b0 + 1);
    if (b1 == std::string_view::npos) return false;
    return parse_int64(t.substr(b0 + 1, b1 - b0 - 1), step);
  } catch (const InputError&) {
    return false;
  }
}

void DumpReader::sort_files_by_first_step() {
  if (files_.size() < 2 || src_) return;
  std::vector<std::pair<int64_t, size_t>> key(files_.size());
  for (size_t i = 0; i < files_.size(); ++i) {
    if (!peek_first_step(files_[i], key[i].first)) return;  // unreadable: keep the given order
    key[i].second = i;
  }
  std::stable_sort(key.begin(), key.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> files;
  std::vector<uint64_t> sizes;
  for (const auto& k : key) {
    files.push_back(files_[k.second]);
    sizes.push_back(sizes_[k.second]);
  }
  files_.swap(files);
  sizes_.swap(sizes);
}

void check_same_ids(const Frame& ref, const Frame& cur) {
  if (ref.id == cur.id) return;
  size_t i = 0, j = 0;
  while (i < ref.id.size() && j < cur.id.size() && ref.id[i] == cur.id[j]) {
    ++i;
    ++j;
  }
  if (i < ref.id.size() && (j >= cur.id.size() || ref.id[i] < cur.id[j]))
    throw InputError(cur.where() + ": atom id " + std::to_string(ref.id[i]) +
                     " of the reference frame (" + ref.where() + ") is missing (" +
                     std::to_string(cur.id.size()) + " atoms vs " + std::to_string(ref.id.size()) + ")");
  throw InputError(cur.where() + ": atom id " + std::to_string(cur.id[j]) +
                   " is not in the reference frame (" + ref.where() + ") (" +
                   std::to_string(cur.id.size()) + " atoms vs " + std::to_string(ref.id.size()) + ")");
}

}  // namespace bga

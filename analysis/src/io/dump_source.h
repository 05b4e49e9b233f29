// SPDX-License-Identifier: GPL-2.0-only
// One dump file being read frame by frame: DumpReader's implementation (internal to
// io/; included by dump_reader.cpp and dump_source.cpp only).
//
// The file's bytes (ByteSource) go through one buffer: text is cut into lines there
// (capped at max_line bytes), binary records are copied out of it (read_exact). A frame
// is read in the same steps for both formats:
//   begin_frame          reset the Frame, name it for error messages
//   read_*_header        TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, ATOMS columns (text
//                        ITEM: sections, or the binary header record)
//   id_column, column_kinds   the checks shared by both formats
//   read_*_rows          the atom rows into ids_raw / scratch (file order), checked
//   end_frame            rows sorted by id into the Frame (duplicates rejected)
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "io/byte_source.h"
#include "io/dump_reader.h"

namespace bga {

struct DumpReader::Source {
  std::string path;
  bool binary = false;
  ByteSource bytes;
  size_t max_line = kDefaultMaxLineBytes;
  int parse_threads = 1;    // threads parsing the rows of a text frame (>= kParallelRows rows)
  static constexpr size_t kParallelRows = 65536;
  const Frame *cur = nullptr;    // frame being read (for the step in error messages)
  std::vector<char> buf;
  size_t pos = 0, end = 0;
  bool eof = false;
  uint64_t consumed = 0;    // bytes consumed before buf[0]
  size_t line = 0;          // number of the last line returned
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
  size_t max_rows(size_t nc) const
  {
    uint64_t bytes = file_bytes * (gzipped ? 64 : 1) + 4096;
    return static_cast<size_t>(bytes / ((binary ? 8 : 2) * std::max<size_t>(nc, 1))) + 1;
  }

  Source(const std::string &p, size_t max_line_bytes);

  uint64_t compressed_offset() const { return bytes.offset(); }

  // Reads more bytes into the buffer (after compacting). Returns bytes added.
  size_t fill()
  {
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

  bool last_unterminated = false;    // the last line returned had no '\n' (end of file)
  bool getline(std::string_view &out)
  {
    last_unterminated = false;
    for (;;) {
      const char *b = buf.data() + pos;
      const void *nl = std::memchr(b, '\n', end - pos);
      if (nl) {
        const char *e = static_cast<const char *>(nl);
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
        fail(*cur,
             "line longer than " + std::to_string(max_line) +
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
  void unget()
  {
    pos = last_start;
    --line;
  }

  // binary: exact read of n bytes; false if nothing at all was available (clean EOF
  // only allowed when allow_eof), throws on a partial read.
  bool read_exact(void *dst, size_t n, bool allow_eof, const std::string &ctx)
  {
    char *d = static_cast<char *>(dst);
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

  [[noreturn]] void fail(const Frame &f, const std::string &msg) const
  {
    std::string s = "file " + path + ", frame " + std::to_string(frame_index);
    if (f.step != std::numeric_limits<int64_t>::min())
      s += " (step " + std::to_string(f.step) + ")";
    if (binary)
      s += ", byte " + std::to_string(offset());
    else
      s += ", line " + std::to_string(line);
    throw InputError(s + ": " + msg);
  }

  // Reads the next frame into f; false at the end of the file.
  bool next_text(Frame &f);
  bool next_binary(Frame &f, const std::vector<std::string> &default_cols);

 private:
  // kind of each column for the value checks: 1 coordinate (must be finite), 2 integer
  // column (int32 range), 0 other
  using ColumnKinds = std::vector<char>;

  void begin_frame(Frame &f);
  int id_column(const Frame &f) const;
  static ColumnKinds column_kinds(const Frame &f);
  void end_frame(Frame &f, size_t first_row_line);
  void sort_rows(Frame &f, size_t first_row_line);

  // text: the header up to ITEM: ATOMS (returns the number of atoms), its BOX BOUNDS
  // item, the rows
  size_t read_text_header(Frame &f, std::string_view first_line);
  void read_text_box(Frame &f, std::string_view flags_text);
  void read_text_rows(Frame &f, size_t n, int cid, const ColumnKinds &kind);
  size_t read_text_rows_parallel(Frame &f, size_t n, const ColumnKinds &kind, int cid);
  // binary: the header record (false at a clean end of file; natoms set), the chunks
  // of rows
  bool read_binary_header(Frame &f, const std::vector<std::string> &default_cols,
                          const std::string &ctx, size_t &natoms);
  void read_binary_rows(Frame &f, size_t n, int cid, const ColumnKinds &kind,
                        const std::string &ctx);
};

}    // namespace bga

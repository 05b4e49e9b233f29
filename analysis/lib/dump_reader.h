// SPDX-License-Identifier: GPL-2.0-only
// Streaming reader for LAMMPS dumps: text (dump atom / dump custom), gzip'ed text
// (.gz) and binary (.bin, with or without the DUMPCUSTOM magic header).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bga {

struct Box {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // lo/hi of the (untilted) box, not bounding box
  double xy = 0, xz = 0, yz = 0;
  bool triclinic = false;
  std::string bflags[3];  // e.g. "pp", "ff", "fs", "mm" (empty if the file had none)
};

struct Frame {
  int64_t step = 0;
  Box box;
  std::string source;                  // file the frame came from
  size_t index = 0;                    // 0-based frame index within `source`
  size_t line = 0;                     // line (text) or byte offset (binary) where the frame starts
  std::vector<std::string> columns;    // column names as in the file
  std::vector<int64_t> id;             // atom ids, sorted ascending
  std::vector<double> data;            // id.size() x columns.size(), row-major, rows sorted by id
  bool binary = false;                 // from a binary dump (rows are named by index, not line)
  size_t first_row_line = 0;           // text: line of the first atom row
  std::vector<size_t> row_index;       // row in the file of each sorted row (empty: same order)
  int col(const std::string& name) const;  // index or -1
  double get(size_t row, int c) const { return data[row * columns.size() + c]; }
  size_t natoms() const { return id.size(); }
  // unwrapped Cartesian positions (from xu / x+image / xsu / xs+image, triclinic aware),
  // 3 per row. Throws InputError if no coordinate triplet exists.
  std::vector<double> positions() const;
  // "file F, frame K (step S)" for error messages
  std::string where() const;
  // where() + ", line L" (text) or ", row R" (binary) of sorted row `row`
  std::string row_where(size_t row) const;
};

// Default cap of one text line (dump or fracture log): a longer line is an error
// naming the option that raises it (--max-line-bytes), so a corrupt file cannot make
// the reader buffer gigabytes. LAMMPS rows are < 1 KB even with hundreds of columns.
constexpr size_t kDefaultMaxLineBytes = size_t(1) << 20;

class DumpReader {
 public:
  // Each entry is a file name or a pattern with one '*' in the file name (LAMMPS
  // series: the '*' stands for the step; files are ordered by that number).
  explicit DumpReader(const std::vector<std::string>& paths_or_patterns, bool quiet = true);
  ~DumpReader();
  DumpReader(const DumpReader&) = delete;
  DumpReader& operator=(const DumpReader&) = delete;
  // Reads the next frame; false at end of all files. Throws InputError naming file,
  // frame and line.
  bool next(Frame& f);
  // Files after pattern expansion.
  const std::vector<std::string>& files() const { return files_; }
  // Column names to assume for binary dumps without names (old revision), e.g.
  // {"id","type","xs","ys","zs"}. Default: dump atom layout guessed from size.
  void set_binary_columns(std::vector<std::string> cols) { bin_columns_ = std::move(cols); }
  // Longest accepted text line (default kDefaultMaxLineBytes).
  void set_max_line_bytes(size_t n) { max_line_ = n; }
  // Orders the files by the TIMESTEP of their first frame (stable; a file whose first
  // step cannot be read keeps the order given, and its error comes when it is read).
  void sort_files_by_first_step();
  // Frames must come in increasing TIMESTEP (off by default; the commands turn it
  // on): next() throws InputError naming both frames when a frame's step is not above
  // the previous one's.
  void set_require_increasing_steps(bool on) { increasing_ = on; }
  size_t frames_read() const { return frames_read_; }

  struct Source;  // implementation detail

 private:
  bool open_next_file();
  void report_progress(bool final);
  std::vector<std::string> files_;
  std::vector<uint64_t> sizes_;
  uint64_t total_bytes_ = 0, done_bytes_ = 0;
  size_t file_idx_ = 0;
  std::unique_ptr<Source> src_;
  std::vector<std::string> bin_columns_;
  bool quiet_ = true;
  size_t frames_read_ = 0;
  size_t max_line_ = kDefaultMaxLineBytes;
  bool increasing_ = false;
  bool have_prev_ = false;
  int64_t prev_step_ = 0;
  std::string prev_where_;
  double t_start_ = 0, t_last_report_ = 0;
};

// TIMESTEP of the first frame of a dump file (text, gzip or binary); false if it
// cannot be read (the file is then left for the reader to report).
bool peek_first_step(const std::string& path, int64_t& step);

// Expand a list of names/patterns into files (InputError if a pattern matches nothing,
// a file does not exist or is a directory).
std::vector<std::string> expand_dump_paths(const std::vector<std::string>& paths_or_patterns);

// Throws InputError unless `cur` has exactly the atom ids of `ref` (both sorted),
// naming the first duplicate/missing/extra id and both frames.
void check_same_ids(const Frame& ref, const Frame& cur);

}  // namespace bga

// SPDX-License-Identifier: GPL-2.0-only
// Streaming reader for LAMMPS dumps: text (dump atom / dump custom), gzip'ed text
// (.gz) and binary (.bin, with or without the DUMPCUSTOM magic header), one Frame at a
// time, from one file, several files or a '*' series.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/limits.h"
#include "io/frame.h"

namespace bga {

class DumpReader {
 public:
  // Each entry is a file name or a pattern with one '*' in the file name (LAMMPS
  // series: the '*' stands for the step; files are ordered by that number).
  explicit DumpReader(const std::vector<std::string> &paths_or_patterns, bool quiet = true);
  ~DumpReader();
  DumpReader(const DumpReader &) = delete;
  DumpReader &operator=(const DumpReader &) = delete;
  // Reads the next frame; false at end of all files. Throws InputError naming file,
  // frame and line.
  bool next(Frame &f);
  // Files after pattern expansion.
  const std::vector<std::string> &files() const { return files_; }
  // Column names to assume for binary dumps without names (old revision), e.g.
  // {"id","type","xs","ys","zs"}. Default: dump atom layout guessed from size.
  void set_binary_columns(std::vector<std::string> cols) { bin_columns_ = std::move(cols); }
  // Longest accepted text line (default kDefaultMaxLineBytes).
  void set_max_line_bytes(size_t n) { max_line_ = n; }
  // Threads parsing the atom rows of large text frames (default 1; the frames read are
  // the same for any number).
  void set_parse_threads(int n);
  // Orders the files by the TIMESTEP of their first frame (stable; a file whose first
  // step cannot be read keeps the order given, and its error comes when it is read).
  void sort_files_by_first_step();
  // Frames must come in increasing TIMESTEP (off by default; the commands turn it
  // on): next() throws InputError naming both frames when a frame's step is not above
  // the previous one's.
  void set_require_increasing_steps(bool on) { increasing_ = on; }
  size_t frames_read() const { return frames_read_; }

  struct Source;    // implementation detail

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
  int parse_threads_ = 1;
  bool increasing_ = false;
  bool have_prev_ = false;
  int64_t prev_step_ = 0;
  std::string prev_where_;
  double t_start_ = 0, t_last_report_ = 0;
};

// TIMESTEP of the first frame of a dump file (text, gzip or binary); false if it
// cannot be read (the file is then left for the reader to report).
bool peek_first_step(const std::string &path, int64_t &step);

// Expand a list of names/patterns into files (InputError if a pattern matches nothing,
// a file does not exist or is a directory).
std::vector<std::string> expand_dump_paths(const std::vector<std::string> &paths_or_patterns);

// Throws InputError unless `cur` has exactly the atom ids of `ref` (both sorted),
// naming the first duplicate/missing/extra id and both frames.
void check_same_ids(const Frame &ref, const Frame &cur);

}    // namespace bga

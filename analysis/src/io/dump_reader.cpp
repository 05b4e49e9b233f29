// SPDX-License-Identifier: GPL-2.0-only
// Streaming LAMMPS dump reader (text, .gz, binary): files, patterns, frame order and
// progress. The parsing of one file is DumpReader::Source (dump_source.h), its bytes come
// from a ByteSource (byte_source.h). See dump_reader.h.
#include "io/dump_reader.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "core/clock.h"
#include "core/errors.h"
#include "io/byte_source.h"
#include "io/dump_source.h"
#include "io/text_scan.h"

namespace bga {

namespace fs = std::filesystem;
using scan::ends_with;
using scan::parse_int64;
using scan::trim;

std::vector<std::string> expand_dump_paths(const std::vector<std::string> &in)
{
  std::vector<std::string> out;
  for (const auto &p : in) {
    fs::path path(p);
    std::string name = path.filename().string();
    size_t star = name.find('*');
    if (star == std::string::npos) {
      std::error_code ec;
      if (fs::is_directory(path, ec))
        throw InputError("cannot open file " + p + ": is a directory");
      if (!fs::is_regular_file(path, ec))
        throw InputError("cannot open file " + p + ": no such file");
      out.push_back(p);
      continue;
    }
    if (path.parent_path().string().find('*') != std::string::npos)
      throw InputError("pattern " + p + ": '*' is only allowed in the file name");
    if (name.find('*', star + 1) != std::string::npos)
      throw InputError("pattern " + p + ": only one '*' is allowed");
    std::string pre = name.substr(0, star), suf = name.substr(star + 1);
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    std::vector<std::pair<std::string, std::string>> hits;    // (middle, path)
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
    bool numeric = std::all_of(hits.begin(), hits.end(), [](const auto &h) {
      return !h.first.empty() && h.first.size() < 19 &&
          std::all_of(h.first.begin(), h.first.end(), [](char c) {
            return c >= '0' && c <= '9';
          });
    });
    std::sort(hits.begin(), hits.end(), [&](const auto &a, const auto &b) {
      if (numeric) return std::stoll(a.first) < std::stoll(b.first);
      return a.first < b.first;
    });
    for (auto &h : hits) out.push_back(h.second);
  }
  return out;
}

DumpReader::DumpReader(const std::vector<std::string> &paths, bool quiet) : quiet_(quiet)
{
  if (paths.empty()) throw InputError("no dump file given");
  files_ = expand_dump_paths(paths);
  for (const auto &f : files_) {
    std::error_code ec;
    uint64_t s = fs::file_size(f, ec);
    sizes_.push_back(ec ? 0 : s);
    total_bytes_ += sizes_.back();
  }
  t_start_ = t_last_report_ = now_s();
}

DumpReader::~DumpReader() = default;

void DumpReader::set_parse_threads(int n)
{
  parse_threads_ = std::max(1, n);
  if (src_) src_->parse_threads = parse_threads_;
}

bool DumpReader::open_next_file()
{
  if (src_) {
    done_bytes_ += sizes_[file_idx_ - 1];
    src_.reset();
  }
  if (file_idx_ >= files_.size()) return false;
  src_ = std::make_unique<Source>(files_[file_idx_], max_line_);
  src_->parse_threads = parse_threads_;
  ++file_idx_;
  return true;
}

void DumpReader::report_progress(bool final)
{
  if (quiet_) return;
  double t = now_s();
  if (!final && (frames_read_ < 2 || t - t_last_report_ < 1.0)) return;
  if (final && t_last_report_ == t_start_) return;    // nothing was printed: stay silent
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

bool DumpReader::next(Frame &f)
{
  for (;;) {
    if (!src_ && !open_next_file()) {
      report_progress(true);
      return false;
    }
    bool ok = src_->binary ? src_->next_binary(f, bin_columns_) : src_->next_text(f);
    if (ok) {
      if (increasing_) {
        if (have_prev_ && f.step <= prev_step_)
          throw InputError(f.where() + ": frames out of time order: step " +
                           std::to_string(f.step) + " comes after step " +
                           std::to_string(prev_step_) + " (" + prev_where_ +
                           "); give the dumps in time order, or --any-order to use them as given");
        have_prev_ = true;
        prev_step_ = f.step;
        prev_where_ = f.where();
      }
      ++frames_read_;
      report_progress(false);
      return true;
    }
    if (src_->frame_index == 0)
      throw InputError("file " + src_->path + ": no frame in file (empty?)");
    if (!open_next_file()) {
      report_progress(true);
      return false;
    }
  }
}

bool peek_first_step(const std::string &path, int64_t &step)
{
  try {
    ByteSource b(path, 16384);    // reads at most a few blocks of the file
    char head[4096];
    size_t n = 0, k;
    while (n < sizeof head && (k = b.read(head + n, sizeof head - n)) > 0) n += k;
    if (n >= 8) {
      int64_t first;
      std::memcpy(&first, head, 8);
      bool magic = (first == -10 && n >= 18 && std::memcmp(head + 8, "DUMPCUSTOM", 10) == 0) ||
          (first == -8 && n >= 16 && std::memcmp(head + 8, "DUMPATOM", 8) == 0);
      if (magic) {    // magic, endian flag, revision, step
        size_t at = 8 + static_cast<size_t>(-first) + 8;
        if (n < at + 8) return false;
        std::memcpy(&step, head + at, 8);
        return true;
      }
    }
    std::string base = ends_with(path, ".gz") ? path.substr(0, path.size() - 3) : path;
    if (ends_with(base, ".bin")) {    // old binary format: the step comes first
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
  } catch (const InputError &) {
    return false;
  }
}

void DumpReader::sort_files_by_first_step()
{
  if (files_.size() < 2 || src_) return;
  std::vector<std::pair<int64_t, size_t>> key(files_.size());
  for (size_t i = 0; i < files_.size(); ++i) {
    if (!peek_first_step(files_[i], key[i].first)) return;    // unreadable: keep the given order
    key[i].second = i;
  }
  std::stable_sort(key.begin(), key.end(), [](const auto &a, const auto &b) {
    return a.first < b.first;
  });
  std::vector<std::string> files;
  std::vector<uint64_t> sizes;
  for (const auto &k : key) {
    files.push_back(files_[k.second]);
    sizes.push_back(sizes_[k.second]);
  }
  files_.swap(files);
  sizes_.swap(sizes);
}

void check_same_ids(const Frame &ref, const Frame &cur)
{
  if (ref.id == cur.id) return;
  size_t i = 0, j = 0;
  while (i < ref.id.size() && j < cur.id.size() && ref.id[i] == cur.id[j]) {
    ++i;
    ++j;
  }
  if (i < ref.id.size() && (j >= cur.id.size() || ref.id[i] < cur.id[j]))
    throw InputError(cur.where() + ": atom id " + std::to_string(ref.id[i]) +
                     " of the reference frame (" + ref.where() + ") is missing (" +
                     std::to_string(cur.id.size()) + " atoms vs " + std::to_string(ref.id.size()) +
                     ")");
  throw InputError(cur.where() + ": atom id " + std::to_string(cur.id[j]) +
                   " is not in the reference frame (" + ref.where() + ") (" +
                   std::to_string(cur.id.size()) + " atoms vs " + std::to_string(ref.id.size()) +
                   ")");
}

}    // namespace bga

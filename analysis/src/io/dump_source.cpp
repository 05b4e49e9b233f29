// SPDX-License-Identifier: GPL-2.0-only
// Frame parsing of one dump file (text and binary). See dump_source.h for the steps.
#include "io/dump_source.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "core/big_buffer.h"
#include "core/parallel.h"
#include "io/text_scan.h"

namespace bga {

namespace fs = std::filesystem;
using scan::ends_with;
using scan::is_space;
using scan::parse_double;
using scan::parse_int64;
using scan::printable;
using scan::split_ws;
using scan::trim;

namespace {

  const char *bflag_char(int b)
  {
    switch (b) {
      case 0:
        return "p";
      case 1:
        return "f";
      case 2:
        return "s";
      case 3:
        return "m";
      default:
        return nullptr;
    }
  }

  // Integer columns the commands use: they must hold integers in the int32 range (a NaN
  // or 1e300 image flag or type is an error, not INT_MIN).
  bool is_int_name(const std::string &c)
  {
    return c == "type" || c == "ix" || c == "iy" || c == "iz" || c == "mol" || c == "valid";
  }
  inline bool is_int32_value(double v)
  {
    return v == std::floor(v) && v >= -2147483648.0 && v <= 2147483647.0;
  }

  // The id column: an integer, or an integral "12.0"-style number; the end of the field,
  // nullptr when it is neither (v is then unspecified).
  const char *parse_id(const char *p, const char *e, int64_t &v)
  {
    v = 0;
    auto res = std::from_chars(p, e, v);
    const char *q = res.ec == std::errc() ? res.ptr : nullptr;
    if (q && q < e && !is_space(*q)) {
      double d;
      q = parse_double(p, e, d);
      if (q && d == std::floor(d) && std::fabs(d) < 9e15)
        v = static_cast<int64_t>(d);
      else
        q = nullptr;
    }
    return q;
  }

  // One atom row (without its newline) as read_text_rows accepts it: the same checks,
  // the same values; false on anything read_text_rows would reject (it then reparses the
  // rows and names the error).
  bool parse_row_fast(const char *p, const char *e, size_t nc, int cid, const char *kind,
                      double *out, int64_t &id)
  {
    if (e > p && e[-1] == '\r') --e;
    for (size_t c = 0; c < nc; ++c) {
      while (p < e && is_space(*p)) ++p;
      if (p == e) return false;
      const char *q;
      if (static_cast<int>(c) == cid) {
        int64_t v;
        q = parse_id(p, e, v);
        id = v;
        out[c] = static_cast<double>(v);
      } else {
        q = parse_double(p, e, out[c]);
        if (q && kind[c] == 1 && !std::isfinite(out[c])) return false;
        if (q && kind[c] == 2 && !is_int32_value(out[c])) return false;
      }
      if (!q || (q < e && !is_space(*q))) return false;
      p = q;
    }
    while (p < e && is_space(*p)) ++p;
    return p == e;
  }

  bool is_coord_name(const std::string &c)
  {
    static const char *names[] = {"x",  "y",  "z",  "xs",  "ys",  "zs",
                                  "xu", "yu", "zu", "xsu", "ysu", "zsu"};
    for (const char *n : names)
      if (c == n) return true;
    return false;
  }

  // Sets lo/hi (and the tilts) of the box from the values of the file. Triclinic dumps
  // give the bounding box: lo/hi of the parallelepiped are recovered from it.
  void set_box(Box &b, const double lo[3], const double hi[3], const double *tilt)
  {
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = lo[k];
      b.hi[k] = hi[k];
    }
    if (!tilt) return;
    b.triclinic = true;
    b.xy = tilt[0];
    b.xz = tilt[1];
    b.yz = tilt[2];
    const double xy = b.xy, xz = b.xz, yz = b.yz;
    const double xmin = std::min({0.0, xy, xz, xy + xz}), xmax = std::max({0.0, xy, xz, xy + xz});
    b.lo[0] -= xmin;
    b.hi[0] -= xmax;
    b.lo[1] -= std::min(0.0, yz);
    b.hi[1] -= std::max(0.0, yz);
  }

}    // namespace

DumpReader::Source::Source(const std::string &p, size_t max_line_bytes) :
    path(p), bytes(p), max_line(max_line_bytes)
{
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

// ------------------------------------------------------- steps shared by both formats

void DumpReader::Source::begin_frame(Frame &f)
{
  cur = &f;
  f.step = std::numeric_limits<int64_t>::min();
  f.source = path;
  f.index = frame_index;
  f.box = Box();
  f.columns.clear();
}

int DumpReader::Source::id_column(const Frame &f) const
{
  int cid = f.col("id");
  if (cid < 0) fail(f, "missing column 'id'");
  return cid;
}

DumpReader::Source::ColumnKinds DumpReader::Source::column_kinds(const Frame &f)
{
  const size_t nc = f.columns.size();
  ColumnKinds kind(nc, 0);
  for (size_t i = 0; i < nc; ++i)
    kind[i] = is_coord_name(f.columns[i]) ? 1 : is_int_name(f.columns[i]) ? 2 : 0;
  return kind;
}

void DumpReader::Source::end_frame(Frame &f, size_t first_row_line)
{
  sort_rows(f, first_row_line);
  ++frame_index;
}

// Sorts the rows held in ids_raw/scratch by id into f.id/f.data; rejects duplicates.
void DumpReader::Source::sort_rows(Frame &f, size_t first_row_line)
{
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
    std::sort(perm.begin(), perm.end(), [&](size_t a, size_t b) {
      return ids_raw[a] < ids_raw[b];
    });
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
  f.row_index.swap(perm);    // (perm gets the previous frame's vector back: no allocation)
}

// ------------------------------------------------------------------------------ text

bool DumpReader::Source::next_text(Frame &f)
{
  begin_frame(f);
  std::string_view ln;
  do {
    if (!getline(ln)) return false;
  } while (trim(ln).empty());
  f.line = line;
  const size_t n = read_text_header(f, ln);
  const int cid = id_column(f);
  const size_t nc = f.columns.size();
  for (size_t i = 0; i < nc; ++i)
    for (size_t j = i + 1; j < nc; ++j)
      if (f.columns[i] == f.columns[j]) fail(f, "duplicate column '" + f.columns[i] + "'");
  const size_t first_row_line = line + 1;
  read_text_rows(f, n, cid, column_kinds(f));
  end_frame(f, first_row_line);
  return true;
}

// The ITEM: sections from `ln` (the first line of the frame) up to and including
// ITEM: ATOMS; sets step, box and columns and returns the number of atoms.
size_t DumpReader::Source::read_text_header(Frame &f, std::string_view ln)
{
  bool have_step = false, have_box = false;
  int64_t natoms = -1;
  for (;;) {
    std::string_view t = trim(ln);
    if (t.substr(0, 5) != "ITEM:")
      fail(f, "expected an 'ITEM:' line, found '" + printable(t) + "'");
    std::string_view item = trim(t.substr(5));
    if (item == "TIMESTEP") {
      if (!getline(ln) || !parse_int64(ln, f.step)) fail(f, "bad or missing TIMESTEP value");
      have_step = true;
    } else if (item == "NUMBER OF ATOMS") {
      if (!getline(ln) || !parse_int64(ln, natoms) || natoms < 0)
        fail(f, "bad or missing NUMBER OF ATOMS value");
    } else if (item.substr(0, 10) == "BOX BOUNDS") {
      read_text_box(f, item.substr(10));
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
  if (f.columns.empty()) fail(f, "ITEM: ATOMS without column names");
  return static_cast<size_t>(natoms);
}

// ITEM: BOX BOUNDS [xy xz yz] [3 boundary flags] (`flags`: the rest of the item line),
// then one line per dimension: lo hi [tilt].
void DumpReader::Source::read_text_box(Frame &f, std::string_view flags_text)
{
  std::vector<std::string_view> flags;
  bool triclinic = false;
  for (auto s : split_ws(flags_text)) {
    if (s == "xy" || s == "xz" || s == "yz")
      triclinic = true;
    else
      flags.push_back(s);
  }
  if (!flags.empty() && flags.size() != 3) fail(f, "BOX BOUNDS needs 3 boundary flags");
  for (size_t k = 0; k < flags.size(); ++k) f.box.bflags[k] = std::string(flags[k]);
  double lo[3], hi[3], tilt[3] = {0, 0, 0};
  std::string_view ln;
  for (int k = 0; k < 3; ++k) {
    if (!getline(ln)) fail(f, "truncated BOX BOUNDS");
    auto v = split_ws(ln);
    size_t need = triclinic ? 3 : 2;
    if (v.size() != need) fail(f, "BOX BOUNDS line needs " + std::to_string(need) + " numbers");
    double d[3];
    for (size_t j = 0; j < need; ++j) {
      const char *e = v[j].data() + v[j].size();
      const char *p = parse_double(v[j].data(), e, d[j]);
      if (p != e || !std::isfinite(d[j]))
        fail(f, "bad number '" + printable(v[j]) + "' in BOX BOUNDS");
    }
    lo[k] = d[0];
    hi[k] = d[1];
    if (triclinic) tilt[k] = d[2];
  }
  set_box(f.box, lo, hi, triclinic ? tilt : nullptr);
}

// n atom rows of f.columns.size() values each, checked as they are parsed; the id
// column (cid) must hold integers ("12.0" accepted), the columns of kind 1 finite
// values, those of kind 2 int32 integers.
// Rows parsed by parse_threads threads, one buffer at a time: the complete lines in
// the buffer are cut into slices at line ends, parsed into ids_raw / scratch and
// consumed. Returns the number of rows done (ids_raw / scratch hold them); it stops
// before a buffer with a row that does not parse (or a line longer than max_line), and
// at a line that does not fit the buffer or ends the file without a newline:
// read_text_rows reads the rest one by one and names any error.
size_t DumpReader::Source::read_text_rows_parallel(Frame &f, size_t n, const ColumnKinds &kind,
                                                   int cid)
{
  const size_t nc = f.columns.size();
  const size_t nt = static_cast<size_t>(std::max(1, parse_threads));
  if (n > max_rows(nc)) return 0;    // (a corrupt row count: no big reservation)
  ids_raw.clear();
  scratch.clear();
  reserve_big(ids_raw, n);
  reserve_big(scratch, n * nc);
  ids_raw.resize(n);
  scratch.resize(n * nc);
  std::vector<size_t> cut(nt + 1), first(nt + 1);
  std::vector<char> ok(nt);
  size_t done = 0;
  while (done < n) {
    if (!eof && end - pos < buf.size() / 2) {    // (fill moves the unread bytes to the front)
      fill();
      while (!eof && end < buf.size())
        if (fill() == 0) break;
    }
    const char *b = buf.data() + pos;
    size_t len = end - pos;
    while (len > 0 && b[len - 1] != '\n') --len;    // up to the last complete line
    if (len == 0) break;
    // slices of about len/nt bytes ending at line ends, their first rows
    auto slice_cuts = [&](size_t total) {
      cut[0] = 0;
      for (size_t k = 1; k < nt; ++k) {
        size_t c = std::max(cut[k - 1], total * k / nt);
        const void *nl = c < total ? std::memchr(b + c, '\n', total - c) : nullptr;
        cut[k] = nl ? static_cast<size_t>(static_cast<const char *>(nl) - b) + 1 : total;
      }
      cut[nt] = total;
      first[0] = done;
      for (size_t k = 0; k < nt; ++k)
        first[k + 1] = first[k] + static_cast<size_t>(std::count(b + cut[k], b + cut[k + 1], '\n'));
    };
    slice_cuts(len);
    if (first[nt] > n) {    // the buffer goes past this frame: up to its n-th row
      len = 0;
      for (size_t i = done; i < n; ++i) {
        const void *nl = std::memchr(b + len, '\n', end - pos - len);
        len = static_cast<size_t>(static_cast<const char *>(nl) - b) + 1;
      }
      slice_cuts(len);
    }
    std::fill(ok.begin(), ok.end(), 1);
    parallel_slices(static_cast<int>(nt), nt, 1, [&](int, size_t k0, size_t k1) {
      for (size_t k = k0; k < k1; ++k) {
        const char *p = b + cut[k], *stop = b + cut[k + 1];
        for (size_t r = first[k]; p < stop; ++r) {
          const char *e = static_cast<const char *>(std::memchr(p, '\n', stop - p));
          if (static_cast<size_t>(e - p) > max_line ||
              !parse_row_fast(p, e, nc, cid, kind.data(), &scratch[r * nc], ids_raw[r])) {
            ok[k] = 0;
            break;
          }
          p = e + 1;
        }
      }
    });
    if (std::find(ok.begin(), ok.end(), 0) != ok.end()) break;
    last_start = pos;
    pos += len;
    line += first[nt] - done;
    done = first[nt];
  }
  ids_raw.resize(done);
  scratch.resize(done * nc);
  return done;
}

void DumpReader::Source::read_text_rows(Frame &f, size_t n, int cid, const ColumnKinds &coord)
{
  const size_t nc = f.columns.size();
  size_t r0 = 0;    // rows already parsed (by read_text_rows_parallel)
  if (parse_threads > 1 && n >= kParallelRows) {
    r0 = read_text_rows_parallel(f, n, coord, cid);
    if (r0 == n) return;
  }
  std::string_view ln;
  // rows are appended to reserved storage: no zero-filling of the big arrays
  if (r0 == 0) {
    ids_raw.clear();
    scratch.clear();
    const size_t cap = std::min(n, max_rows(nc));
    reserve_big(ids_raw, cap);
    reserve_big(scratch, cap * nc);
  }
  rowbuf.resize(nc);
  double *out = rowbuf.data();
  for (size_t r = r0; r < n; ++r) {
    if (!getline(ln))
      fail(f,
           "truncated frame: expected " + std::to_string(n) + " atoms, got " + std::to_string(r));
    if (last_unterminated)
      fail(f,
           "truncated atom row at end of file (no newline): expected " + std::to_string(n) +
               " atoms");
    const char *p = ln.data();
    const char *e = p + ln.size();
    for (size_t c = 0; c < nc; ++c) {
      while (p < e && is_space(*p)) ++p;
      if (p == e) {
        if (c == 0 && ln.substr(0, 5) == "ITEM:")
          fail(f,
               "truncated frame: expected " + std::to_string(n) + " atoms, got " +
                   std::to_string(r));
        fail(f, "atom row has " + std::to_string(c) + " values, expected " + std::to_string(nc));
      }
      const char *q;
      if (static_cast<int>(c) == cid) {
        int64_t v;
        q = parse_id(p, e, v);
        ids_raw.push_back(v);
        out[c] = static_cast<double>(v);
      } else {
        q = parse_double(p, e, out[c]);
        if (q && coord[c]) {
          if (coord[c] == 1 && !std::isfinite(out[c]))
            fail(f,
                 "non-finite coordinate '" + printable(std::string_view(p, q - p)) +
                     "' in column " + f.columns[c]);
          if (coord[c] == 2 && !is_int32_value(out[c]))
            fail(f,
                 "bad integer '" + printable(std::string_view(p, q - p)) + "' in column " +
                     f.columns[c] + " (must be an integer in [-2147483648, 2147483647])");
        }
      }
      if (!q || (q < e && !is_space(*q))) {
        const char *te = p;
        while (te < e && !is_space(*te)) ++te;
        fail(f,
             "bad number '" + printable(std::string_view(p, te - p)) + "' in column " +
                 f.columns[c]);
      }
      p = q;
    }
    while (p < e && is_space(*p)) ++p;
    if (p != e) fail(f, "atom row has more than " + std::to_string(nc) + " values");
    scratch.insert(scratch.end(), out, out + nc);
  }
}

// ---------------------------------------------------------------------------- binary

bool DumpReader::Source::next_binary(Frame &f, const std::vector<std::string> &default_cols)
{
  begin_frame(f);
  f.line = offset();
  const std::string ctx = "file " + path + ", frame " + std::to_string(frame_index);
  size_t n = 0;
  if (!read_binary_header(f, default_cols, ctx, n)) return false;
  const int cid = id_column(f);
  read_binary_rows(f, n, cid, column_kinds(f), ctx);
  end_frame(f, 0);
  return true;
}

// The header record (LAMMPS dump_custom binary: optional magic, endian flag and
// revision, then step, atoms, box, columns; revision 2 adds units, time and the column
// names). False at a clean end of file before it.
bool DumpReader::Source::read_binary_header(Frame &f, const std::vector<std::string> &default_cols,
                                            const std::string &ctx, size_t &n)
{
  int64_t first;
  if (!read_exact(&first, 8, true, ctx)) return false;
  int revision = 0;
  if (first < 0) {
    if (first < -64)
      fail(f, "bad binary header (magic string length " + std::to_string(-first) + ")");
    std::string magic(static_cast<size_t>(-first), '\0');
    read_exact(magic.data(), magic.size(), false, ctx);
    if (magic != "DUMPCUSTOM" && magic != "DUMPATOM")
      fail(f, "wrong magic string '" + printable(magic) + "' (expected DUMPCUSTOM)");
    int endian = 0;
    read_exact(&endian, 4, false, ctx);
    if (endian != 1)
      fail(f, "unsupported byte order in binary dump (endian flag " + std::to_string(endian) + ")");
    read_exact(&revision, 4, false, ctx);
    if (revision < 1 || revision > 2)
      fail(f, "unknown binary dump revision " + std::to_string(revision));
    read_exact(&f.step, 8, false, ctx);
  } else {
    f.step = first;
  }
  int64_t natoms;
  read_exact(&natoms, 8, false, ctx);
  if (natoms < 0 || natoms > (int64_t(1) << 40))
    fail(f, "bad number of atoms " + std::to_string(natoms));
  int tri;
  read_exact(&tri, 4, false, ctx);
  if (tri != 0 && tri != 1) fail(f, "bad triclinic flag " + std::to_string(tri));
  int bnd[6];
  read_exact(bnd, sizeof bnd, false, ctx);
  for (int k = 0; k < 3; ++k) {
    const char *a = bflag_char(bnd[2 * k]);
    const char *b = bflag_char(bnd[2 * k + 1]);
    if (!a || !b) fail(f, "bad boundary flags in binary header");
    f.box.bflags[k] = std::string(a) + b;
  }
  double bx[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  read_exact(bx, (tri ? 9 : 6) * sizeof(double), false, ctx);
  for (int k = 0; k < (tri ? 9 : 6); ++k)
    if (!std::isfinite(bx[k])) fail(f, "non-finite box bounds");
  const double lo[3] = {bx[0], bx[2], bx[4]}, hi[3] = {bx[1], bx[3], bx[5]};
  set_box(f.box, lo, hi, tri ? bx + 6 : nullptr);
  int size_one;
  read_exact(&size_one, 4, false, ctx);
  if (size_one <= 0 || size_one > 4096)
    fail(f, "bad number of columns " + std::to_string(size_one));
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
      fail(f,
           "binary header lists " + std::to_string(f.columns.size()) + " column names for " +
               std::to_string(size_one) + " columns");
  } else if (!default_cols.empty()) {
    if (default_cols.size() != static_cast<size_t>(size_one))
      fail(f,
           "given column names do not match the " + std::to_string(size_one) +
               " columns of the file");
    f.columns = default_cols;
  } else if (size_one == 5) {
    f.columns = {"id", "type", "xs", "ys", "zs"};
  } else if (size_one == 8) {
    f.columns = {"id", "type", "xs", "ys", "zs", "ix", "iy", "iz"};
  } else {
    fail(f,
         "binary dump without column names (old revision) and " + std::to_string(size_one) +
             " columns: column names must be given");
  }
  n = static_cast<size_t>(natoms);
  return true;
}

// The chunks of rows (count, then per chunk its number of values and the values),
// checked after they are read: integral ids, finite coordinates (kind 1), int32
// integer columns (kind 2).
void DumpReader::Source::read_binary_rows(Frame &f, size_t n, int cid, const ColumnKinds &coord,
                                          const std::string &ctx)
{
  const size_t nc = f.columns.size();
  const int size_one = static_cast<int>(nc);
  int nchunk;
  read_exact(&nchunk, 4, false, ctx);
  if (nchunk < 0 || nchunk > (1 << 24)) fail(f, "bad chunk count " + std::to_string(nchunk));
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
    fail(f,
         "truncated frame: expected " + std::to_string(n) + " atoms, got " + std::to_string(rows));
  reserve_big(ids_raw, n);    // n rows were read: bounded by the data
  ids_raw.resize(n);
  for (size_t r = 0; r < n; ++r) {
    double d = scratch[r * nc + cid];
    if (!(d == std::floor(d)) || std::fabs(d) > 9e15)
      fail(f, "non-integer atom id in row " + std::to_string(r));
    ids_raw[r] = static_cast<int64_t>(d);
    for (size_t c = 0; c < nc; ++c) {
      if (coord[c] == 1 && !std::isfinite(scratch[r * nc + c]))
        fail(f, "non-finite coordinate in column " + f.columns[c] + " of row " + std::to_string(r));
      if (coord[c] == 2 && !is_int32_value(scratch[r * nc + c]))
        fail(f,
             "bad integer in column " + f.columns[c] + " of row " + std::to_string(r) +
                 " (must be an integer in [-2147483648, 2147483647])");
    }
  }
}

}    // namespace bga

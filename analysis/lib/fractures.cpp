// SPDX-License-Identifier: GPL-2.0-only
#include "fractures.h"

#include "dump_reader.h"
#include "errors.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <cstring>
#include <iterator>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

namespace bga {

namespace {

const double NaN = std::numeric_limits<double>::quiet_NaN();

bool parse_int(const std::string& s, int64_t& v)
{
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    long long r = std::strtoll(s.c_str(), &end, 10);
    if (errno != 0 || *end != '\0') return false;
    v = static_cast<int64_t>(r);
    return true;
}

bool parse_double(const std::string& s, double& v)
{
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    double r = std::strtod(s.c_str(), &end);
    if (errno == ERANGE && std::abs(r) > 1.0) return false;
    if (*end != '\0' || !std::isfinite(r)) return false;
    v = r;
    return true;
}

bool event_less(const FractureEvent& a, const FractureEvent& b)
{
    return std::tie(a.step, a.id1, a.id2) < std::tie(b.step, b.id1, b.id2);
}

} // namespace

namespace {
// std::getline with a cap: false at the end of input; too_long set (and the rest of
// the line left unread) when the line exceeds max bytes.
bool getline_capped(std::istream& in, std::string& line, size_t max, bool& too_long)
{
    line.clear();
    too_long = false;
    std::streambuf* sb = in.rdbuf();
    if (!sb) return false;
    for (;;) {
        int c = sb->sbumpc();
        if (c == std::char_traits<char>::eof()) {
            in.setstate(std::ios::eofbit);
            return !line.empty();
        }
        if (c == '\n') return true;
        if (line.size() >= max) {
            too_long = true;
            return true;
        }
        line.push_back(static_cast<char>(c));
    }
}
} // namespace

std::vector<FractureEvent> parse_fractures(std::istream& in, const std::string& name,
                                           FractureReadInfo* info, size_t max_line_bytes)
{
    FractureReadInfo local;
    FractureReadInfo& inf = info ? *info : local;
    inf = FractureReadInfo{};
    std::vector<FractureEvent> out;
    std::string line;
    int64_t lineno = 0;
    bool new_block = false;   // a header was seen and no event has followed yet
    int64_t last_step = std::numeric_limits<int64_t>::min();
    bool too_long = false;
    while (getline_capped(in, line, max_line_bytes, too_long)) {
        ++lineno;
        if (too_long)
            throw InputError(name + ":" + std::to_string(lineno) + ": line longer than " +
                             std::to_string(max_line_bytes) +
                             " bytes (corrupt file? raise the limit with --max-line-bytes)");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        size_t p = line.find_first_not_of(" \t");
        if (p == std::string::npos) continue;
        if (line[p] == '#') {
            if (line.find("columns:", p) != std::string::npos) {
                ++inf.header_blocks;
                new_block = true;
            }
            continue;
        }
        std::istringstream ss(line);
        std::vector<std::string> f;
        std::string tok;
        while (ss >> tok) f.push_back(tok);
        auto fail = [&](const std::string& why) {
            throw InputError(name + ":" + std::to_string(lineno) + ": " + why);
        };
        if (f.size() != 15)
            fail("expected 15 fields (step time id1 id2 mode x y z nx ny nz fn fs d0 energy), got " +
                 std::to_string(f.size()));
        FractureEvent e;
        int64_t mode = 0;
        if (!parse_int(f[0], e.step)) fail("step is not an integer: '" + f[0] + "'");
        if (!parse_int(f[2], e.id1)) fail("id1 is not an integer: '" + f[2] + "'");
        if (!parse_int(f[3], e.id2)) fail("id2 is not an integer: '" + f[3] + "'");
        if (!parse_int(f[4], mode)) fail("mode is not an integer: '" + f[4] + "'");
        if (mode != 1 && mode != 2) fail("mode must be 1 (tensile) or 2 (shear), got " + f[4]);
        e.mode = static_cast<int>(mode);
        double* dst[] = {&e.time, &e.x, &e.y, &e.z, &e.nx, &e.ny, &e.nz,
                         &e.fn, &e.fs, &e.d0, &e.energy};
        const int idx[] = {1, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14};
        const char* nm[] = {"time", "x", "y", "z", "nx", "ny", "nz", "fn", "fs", "d0", "energy"};
        for (int k = 0; k < 11; ++k)
            if (!parse_double(f[idx[k]], *dst[k]))
                fail(std::string(nm[k]) + " is not a finite number: '" + f[idx[k]] + "'");
        if (new_block && e.step <= last_step && !out.empty()) {
            // restart from an earlier point: the new block supersedes the tail
            auto keep_end = std::remove_if(out.begin(), out.end(),
                                           [&](const FractureEvent& o) { return o.step >= e.step; });
            inf.superseded += static_cast<int64_t>(out.end() - keep_end);
            out.erase(keep_end, out.end());
        }
        new_block = false;
        last_step = e.step;
        out.push_back(e);
    }
    if (in.bad()) throw InputError(name + ": read error");
    std::stable_sort(out.begin(), out.end(), event_less);
    return out;
}

std::vector<FractureEvent> read_fractures(const std::string& path, FractureReadInfo* info,
                                          size_t max_line_bytes)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("cannot open fracture file " + path + ": is a directory");
    std::ifstream in(path);
    if (!in) throw InputError("cannot open fracture file " + path + ": " + std::strerror(errno));
    return parse_fractures(in, path, info, max_line_bytes);
}

int64_t sat_sub(int64_t a, int64_t b)
{
    int64_t r;
    if (!__builtin_sub_overflow(a, b, &r)) return r;
    return b > 0 ? INT64_MIN : INT64_MAX;
}

int64_t sat_add(int64_t a, int64_t b)
{
    int64_t r;
    if (!__builtin_add_overflow(a, b, &r)) return r;
    return b > 0 ? INT64_MAX : INT64_MIN;
}

int64_t IntervalGrid::index(int64_t step) const
{
    if (count <= 0) return -1;
    if (step == origin) return 0;
    if (step < origin) return -1;
    // (origin + k I, origin + (k+1) I]; step - origin < 2^64 always fits unsigned
    uint64_t d = static_cast<uint64_t>(step) - static_cast<uint64_t>(origin);
    uint64_t k = (d - 1) / static_cast<uint64_t>(interval);
    return k < static_cast<uint64_t>(count) ? static_cast<int64_t>(k) : -1;
}

int64_t nice_interval(double raw)
{
    if (!(raw > 1.0)) return 1;
    double e = std::floor(std::log10(raw));
    double p = std::pow(10.0, e);
    const double m[] = {1.0, 2.0, 2.5, 5.0, 10.0};
    double best = m[0] * p;
    for (double c : m)
        if (std::abs(std::log(c * p / raw)) < std::abs(std::log(best / raw))) best = c * p;
    return std::max<int64_t>(1, static_cast<int64_t>(std::llround(best)));
}

void check_interval_grid(const IntervalGrid& g, int64_t max_count)
{
    using i128 = __int128;
    const i128 end = static_cast<i128>(g.origin) + static_cast<i128>(g.count) * g.interval;
    if (g.count > max_count)
        throw InputError(std::to_string(g.count) + " intervals of " + std::to_string(g.interval) +
                         " steps from step " + std::to_string(g.origin) + ": more than --max-intervals " +
                         std::to_string(max_count) + " (give a larger --interval, or raise --max-intervals)");
    if (end > INT64_MAX)
        throw InputError("the intervals of " + std::to_string(g.interval) + " steps from step " +
                         std::to_string(g.origin) + " would end after the largest step " +
                         std::to_string(INT64_MAX) + " (give a smaller --interval)");
}

IntervalGrid make_interval_grid(int64_t first, int64_t last, int64_t interval, int64_t max_count)
{
    using i128 = __int128;
    IntervalGrid g;
    g.interval = std::max<int64_t>(1, interval);
    int64_t q = first / g.interval;
    if (first % g.interval != 0 && first < 0) --q; // floor division
    const i128 origin = static_cast<i128>(q) * g.interval;
    if (origin < INT64_MIN)
        throw InputError("the intervals of " + std::to_string(g.interval) + " steps would begin before step " +
                         std::to_string(INT64_MIN) + " (give a smaller --interval)");
    g.origin = static_cast<int64_t>(origin);
    i128 count = 1;
    if (last > g.origin) count = (static_cast<i128>(last) - origin + g.interval - 1) / g.interval;
    if (count > max_count) {
        // report the count (it may not fit int64 in a message otherwise)
        g.count = count > INT64_MAX ? INT64_MAX : static_cast<int64_t>(count);
        throw InputError((count > INT64_MAX ? std::string("more than 2^63") : std::to_string(g.count)) +
                         " intervals of " + std::to_string(g.interval) + " steps over steps " +
                         std::to_string(first) + ".." + std::to_string(last) + ": more than --max-intervals " +
                         std::to_string(max_count) + " (give a larger --interval, or raise --max-intervals)");
    }
    g.count = static_cast<int64_t>(count);
    check_interval_grid(g, max_count);
    return g;
}

namespace {
void add_event(IntervalCount& c, const FractureEvent& e)
{
    ++c.total;
    if (e.mode == 2) ++c.shear;
    else ++c.tensile;
    c.energy += e.energy;
}
void finish(std::vector<IntervalCount>& v)
{
    for (auto& c : v)
        c.shear_share = c.total > 0 ? static_cast<double>(c.shear) / static_cast<double>(c.total) : NaN;
}
} // namespace

std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent>& ev,
                                              const IntervalGrid& grid)
{
    std::vector<IntervalCount> out(static_cast<size_t>(std::max<int64_t>(0, grid.count)));
    for (size_t k = 0; k < out.size(); ++k) {
        out[k].step_begin = grid.origin + static_cast<int64_t>(k) * grid.interval;
        out[k].step_end = out[k].step_begin + grid.interval;
    }
    for (const auto& e : ev) {
        int64_t k = grid.index(e.step);
        if (k >= 0) add_event(out[static_cast<size_t>(k)], e);
    }
    finish(out);
    return out;
}

std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent>& ev,
                                              const std::vector<std::pair<int64_t, int64_t>>& iv)
{
    std::vector<IntervalCount> out(iv.size());
    std::vector<int64_t> ends(iv.size());
    for (size_t k = 0; k < iv.size(); ++k) {
        out[k].step_begin = iv[k].first;
        out[k].step_end = iv[k].second;
        ends[k] = iv[k].second;
    }
    for (const auto& e : ev) {
        // first interval whose end >= step
        auto it = std::lower_bound(ends.begin(), ends.end(), e.step);
        if (it == ends.end()) continue;
        size_t k = static_cast<size_t>(it - ends.begin());
        bool inside = e.step > iv[k].first || (k == 0 && e.step == iv[k].first);
        if (inside) add_event(out[k], e);
    }
    finish(out);
    return out;
}

double median(std::vector<double> v)
{
    if (v.empty()) return NaN;
    size_t n = v.size();
    std::nth_element(v.begin(), v.begin() + static_cast<long>(n / 2), v.end());
    double hi = v[n / 2];
    if (n % 2 == 1) return hi;
    double lo = *std::max_element(v.begin(), v.begin() + static_cast<long>(n / 2));
    return 0.5 * (lo + hi);
}

double mad_sigma(const std::vector<double>& v)
{
    if (v.empty()) return NaN;
    double m = median(v);
    std::vector<double> d(v.size());
    for (size_t i = 0; i < v.size(); ++i) d[i] = std::abs(v[i] - m);
    return 1.4826 * median(d);
}

PeakResult find_peaks(const std::vector<double>& s, double k, int64_t min_separation)
{
    PeakResult r;
    const int64_t n = static_cast<int64_t>(s.size());
    if (n == 0) return r;
    r.median = median(s);
    r.sigma = mad_sigma(s);
    if (!(r.sigma > 0.0)) {
        double sum = 0.0;
        for (double v : s) sum += std::abs(v - r.median);
        r.sigma = 1.2533 * sum / static_cast<double>(n);
    }
    r.threshold = r.median + k * r.sigma;
    std::vector<Peak> cand;
    for (int64_t i = 0; i < n; ++i) {
        double v = s[static_cast<size_t>(i)];
        if (!(v > r.threshold)) continue;
        bool left_ok = (i == 0) || v >= s[static_cast<size_t>(i - 1)];
        // plateau: look right past equal values
        int64_t j = i + 1;
        while (j < n && s[static_cast<size_t>(j)] == v) ++j;
        bool right_ok = (j == n) || v > s[static_cast<size_t>(j)];
        bool plateau_first = (i == 0) || s[static_cast<size_t>(i - 1)] != v;
        if (left_ok && right_ok && plateau_first) {
            Peak p;
            p.index = i;
            p.value = v;
            cand.push_back(p);
        }
    }
    // enforce minimum separation: greedily accept highest first
    std::vector<size_t> order(cand.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return cand[a].value > cand[b].value; });
    std::vector<Peak> acc;
    std::set<int64_t> taken; // accepted indices: the nearest ones decide (O(n log n))
    for (size_t o : order) {
        const int64_t i = cand[o].index;
        auto it = taken.lower_bound(i);
        bool ok = (it == taken.end() || *it - i >= min_separation) &&
                  (it == taken.begin() || i - *std::prev(it) >= min_separation);
        if (ok) {
            acc.push_back(cand[o]);
            taken.insert(i);
        }
    }
    std::sort(acc.begin(), acc.end(), [](const Peak& a, const Peak& b) { return a.index < b.index; });
    for (auto& p : acc) {
        p.first = p.index;
        while (p.first > 0 && s[static_cast<size_t>(p.first - 1)] > r.threshold) --p.first;
        p.last = p.index;
        while (p.last + 1 < n && s[static_cast<size_t>(p.last + 1)] > r.threshold) ++p.last;
    }
    r.peaks = std::move(acc);
    return r;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b)
{
    const size_t n = std::min(a.size(), b.size());
    if (n < 3) return NaN;
    double ma = 0, mb = 0;
    for (size_t i = 0; i < n; ++i) { ma += a[i]; mb += b[i]; }
    ma /= static_cast<double>(n);
    mb /= static_cast<double>(n);
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; ++i) {
        double da = a[i] - ma, db = b[i] - mb;
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    if (!(saa > 0.0) || !(sbb > 0.0)) return NaN;
    return sab / std::sqrt(saa * sbb);
}

std::vector<double> ranks(const std::vector<double>& v)
{
    const size_t n = v.size();
    std::vector<size_t> o(n);
    std::iota(o.begin(), o.end(), 0);
    std::stable_sort(o.begin(), o.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
    std::vector<double> r(n);
    size_t i = 0;
    while (i < n) {
        size_t j = i;
        while (j + 1 < n && v[o[j + 1]] == v[o[i]]) ++j;
        double avg = 0.5 * (static_cast<double>(i) + static_cast<double>(j)) + 1.0;
        for (size_t t = i; t <= j; ++t) r[o[t]] = avg;
        i = j + 1;
    }
    return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b)
{
    const size_t n = std::min(a.size(), b.size());
    std::vector<double> aa(a.begin(), a.begin() + static_cast<long>(n));
    std::vector<double> bb(b.begin(), b.begin() + static_cast<long>(n));
    return pearson(ranks(aa), ranks(bb));
}

CellCorrelation correlate_cells(const ParticleStrainXZ& f, const std::vector<FractureEvent>& ev,
                                double cell, double x0, double z0, int64_t max_cells)
{
    CellCorrelation c;
    if (!(cell > 0.0)) throw UsageError("cell size must be positive");
    struct Acc { double sum = 0; int64_t n = 0; int64_t frac = 0; };
    std::map<std::pair<int64_t, int64_t>, Acc> cells;
    // grid extent: the particles must span at most max_cells cells (so the cell
    // indices also fit int64)
    double nx = 1, nz = 1;
    for (size_t i = 0; i < f.x.size(); ++i) {
        nx = std::max(nx, std::floor((f.x[i] - x0) / cell) + 1);
        nz = std::max(nz, std::floor((f.z[i] - z0) / cell) + 1);
    }
    if (!(nx * nz <= static_cast<double>(max_cells)))
        throw InputError((f.where.empty() ? "step " + std::to_string(f.step) : f.where) +
                         ": the correlation grid of cell " + csv_num(cell) +
                         " has " + csv_num(nx * nz) + " cells over the particles, more than --max-cells " +
                         std::to_string(max_cells) + " (give a larger --cell, or raise --max-cells)");
    auto key = [&](double x, double z) {
        return std::make_pair(static_cast<int64_t>(std::floor((x - x0) / cell)),
                              static_cast<int64_t>(std::floor((z - z0) / cell)));
    };
    auto inside = [&](double x, double z) {
        double a = std::floor((x - x0) / cell), b = std::floor((z - z0) / cell);
        return a >= 0 && a < nx && b >= 0 && b < nz;
    };
    for (size_t i = 0; i < f.x.size(); ++i) {
        if (!f.valid.empty() && !f.valid[i]) continue;
        if (!std::isfinite(f.value[i])) continue;
        Acc& a = cells[key(f.x[i], f.z[i])];
        a.sum += f.value[i];
        ++a.n;
    }
    for (const auto& e : ev) {
        if (!inside(e.x, e.z)) continue; // (not in a used cell; also keeps the key in range)
        auto it = cells.find(key(e.x, e.z));
        if (it != cells.end()) ++it->second.frac;
    }
    for (const auto& kv : cells) {
        c.counts.push_back(static_cast<double>(kv.second.frac));
        c.mean_strain.push_back(kv.second.sum / static_cast<double>(kv.second.n));
        c.n_fractures += kv.second.frac;
    }
    c.n_cells = static_cast<int64_t>(c.counts.size());
    c.pearson = pearson(c.counts, c.mean_strain);
    c.spearman = spearman(c.counts, c.mean_strain);
    return c;
}

} // namespace bga

// ------------------------------------------------------------ shared I/O
namespace bga {

std::vector<ParticleStrainXZ> read_strain_fields(const std::string& dir_or_pattern,
                                                 const std::string& column, size_t max_line_bytes)
{
    std::string pat = dir_or_pattern;
    std::error_code ec;
    if (std::filesystem::is_directory(dir_or_pattern, ec)) pat = dir_or_pattern + "/particles.*.dump";
    DumpReader rd({pat}, true);
    rd.set_max_line_bytes(max_line_bytes);
    rd.sort_files_by_first_step();
    std::vector<ParticleStrainXZ> out;
    Frame f;
    while (rd.next(f)) {
        ParticleStrainXZ s;
        s.step = f.step;
        s.where = f.where();
        int cv = f.col(column);
        if (cv < 0) throw InputError(f.where() + ": no column '" + column + "' (is this a strain dump?)");
        int cr = f.col("radius");
        int cval = f.col("valid");
        int ctype = f.col("type");
        std::vector<double> pos = f.positions();
        const size_t n = f.natoms();
        s.x.resize(n);
        s.z.resize(n);
        s.value.resize(n);
        if (cr >= 0) s.r.resize(n);
        if (cval >= 0) s.valid.resize(n);
        if (ctype >= 0) s.type.resize(n);
        for (size_t i = 0; i < n; ++i) {
            s.x[i] = pos[3 * i];
            s.z[i] = pos[3 * i + 2];
            s.value[i] = f.get(i, cv);
            // the strain command writes values in the float range; NaN marks no value
            if (std::fabs(s.value[i]) > 3.4028234663852886e38)
                throw InputError(f.row_where(i) + ": strain value " + csv_num(s.value[i]) + " in column " +
                                 column + " is out of range (|value| <= 3.4e38)");
            if (cr >= 0) {
                s.r[i] = f.get(i, cr);
                if (!(s.r[i] >= 0 && s.r[i] <= 1e100))
                    throw InputError(f.row_where(i) + ": bad radius " + csv_num(s.r[i]) + " in column radius");
            }
            if (cval >= 0) s.valid[i] = f.get(i, cval) != 0.0 && std::isfinite(s.value[i]);
            if (ctype >= 0) {
                double t = f.get(i, ctype);
                if (!(t >= 0 && t <= 1e9 && t == std::floor(t)))
                    throw InputError(f.row_where(i) + ": bad atom type " + csv_num(t) + " in column type");
                s.type[i] = static_cast<int>(t);
            }
        }
        if (!out.empty() && s.step <= out.back().step)
            throw InputError(f.where() + ": strain dump steps are not increasing");
        out.push_back(std::move(s));
    }
    if (out.empty()) throw InputError("no strain frames in " + dir_or_pattern);
    return out;
}

std::string csv_num(double v)
{
    if (std::isnan(v)) return "nan";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

void make_output_dir(const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw InputError("cannot create output directory " + dir + (ec ? ": " + ec.message() : ""));
}

} // namespace bga

namespace bga {

double option_double(const std::string& opt, const std::string& value)
{
    double v = 0;
    if (!parse_double(value, v)) throw UsageError(opt + ": not a number: '" + value + "'");
    return v;
}

int64_t option_int(const std::string& opt, const std::string& value)
{
    int64_t v = 0;
    if (!parse_int(value, v)) throw UsageError(opt + ": not an integer: '" + value + "'");
    return v;
}

} // namespace bga

// SPDX-License-Identifier: GPL-2.0-only
// Reliability fuzz of bondgran-analyze (ctest analysis.reliability_fuzz).
//
// Mutates the seeds of analysis/fuzz/corpus with a fixed-seed generator (bit flips,
// truncations, huge / NaN / inf / out-of-range numbers, duplicated and removed
// (header) lines, swapped lines, garbage tokens, long lines) and runs the real
// bondgran-analyze binary on every mutant: `strain` on dump mutants, `faults` and
// `fractures --strain` on dump and strain-dump mutants, `fractures` (with several
// --interval values) on fracture-log mutants. A run fails the test when
//   - it is killed by a signal, or runs longer than the time limit (SIGALRM);
//   - its peak resident memory (getrusage) exceeds the cap, or it reports being
//     out of memory (the address space is limited with RLIMIT_AS as a safety net);
//   - it exits with a status other than 0 (success) or 1 (input error), or with 1
//     without naming the input file on stderr;
//   - it exits 0 and an output file holds a non-finite number (any `inf`; `nan`
//     only where the format documents "no value": see kNanAllowed), a .vtu array
//     holds a non-finite float, or the fracture interval table is inconsistent
//     (intervals not contiguous, an event outside every interval or outside its own,
//     counts not adding up to the events).
// usage: bga_reliability_fuzz EXE CORPUS_DIR WORK_DIR [MUTANTS_PER_SEED] [SECONDS]
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr long kMaxRssKb = 256 * 1024;               // resident memory cap of one run
constexpr rlim_t kAddressSpace = rlim_t(3) << 30;    // RLIMIT_AS safety net (threads reserve some)
constexpr unsigned kTimeLimit = 20;                  // seconds per run

std::string read_all(const fs::path &p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void write_all(const fs::path &p, const std::string &s)
{
  std::ofstream o(p, std::ios::binary);
  o.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::string gunzip(const std::string &in)
{
  std::string out;
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) return out;
  z.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  char buf[65536];
  int r = Z_OK;
  while (r == Z_OK) {
    z.next_out = reinterpret_cast<Bytef *>(buf);
    z.avail_out = sizeof buf;
    r = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  return out;
}

std::string gzip(const std::string &in, int level = 6)
{
  z_stream z{};
  deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out;
  z.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  char buf[65536];
  int r = Z_OK;
  while (r != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef *>(buf);
    z.avail_out = sizeof buf;
    r = deflate(&z, Z_FINISH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  deflateEnd(&z);
  return out;
}

// ------------------------------------------------------------------ mutations

const char *kSpecial[] = {"nan",
                          "-nan",
                          "NaN",
                          "inf",
                          "-inf",
                          "Infinity",
                          "1e308",
                          "-1e308",
                          "1e309",
                          "1e200",
                          "4.9e-324",
                          "1e-320",
                          "9223372036854775807",
                          "-9223372036854775808",
                          "9223372036854775808",
                          "18446744073709551616",
                          "2147483648",
                          "4294967296",
                          "-2147483649",
                          "0",
                          "-0",
                          "0.5",
                          "1.5",
                          "-1",
                          "1e19",
                          "3e7",
                          "0x10",
                          "1e+",
                          ""};

struct Mutator {
  std::mt19937_64 rng;
  explicit Mutator(uint64_t seed) : rng(seed) {}
  size_t pick(size_t n) { return n ? static_cast<size_t>(rng() % n) : 0; }

  static std::vector<std::pair<size_t, size_t>> lines(const std::string &s)
  {
    std::vector<std::pair<size_t, size_t>> v;    // [begin, end) including '\n'
    size_t b = 0;
    while (b < s.size()) {
      size_t e = s.find('\n', b);
      e = e == std::string::npos ? s.size() : e + 1;
      v.emplace_back(b, e);
      b = e;
    }
    return v;
  }
  // numeric tokens (start, length)
  static std::vector<std::pair<size_t, size_t>> numbers(const std::string &s)
  {
    std::vector<std::pair<size_t, size_t>> v;
    size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      size_t j = i;
      while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j > i && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '-' || s[i] == '.'))
        v.emplace_back(i, j - i);
      i = j;
    }
    return v;
  }

  std::string text(std::string s, bool frac_log)
  {
    // mostly one operation, so that many mutants still reach the computations
    int n_ops = pick(4) == 0 ? 2 : 1;
    for (int op = 0; op < n_ops; ++op) {
      auto ls = lines(s);
      size_t which = pick(14);
      if (which >= 10) which = 2;    // special numbers: 5 in 14
      switch (which) {
        case 0: {    // bit flips
          for (int k = 0, m = 1 + static_cast<int>(pick(4)); k < m && !s.empty(); ++k)
            s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
          break;
        }
        case 1:    // truncation
          s.resize(pick(s.size() + 1));
          break;
        case 2:
        case 3:
        case 4: {    // special numbers (the most productive operator)
          auto nums = numbers(s);
          for (int k = 0, m = pick(3) == 0 ? 2 : 1; k < m && !nums.empty(); ++k) {
            auto t = nums[pick(nums.size())];
            s.replace(t.first, t.second, kSpecial[pick(sizeof kSpecial / sizeof *kSpecial)]);
            nums = numbers(s);
          }
          break;
        }
        case 5: {    // duplicate a line (header lines preferred)
          if (ls.empty()) break;
          auto l = ls[pick(ls.size())];
          for (int tries = 0; tries < 8; ++tries) {
            auto c = ls[pick(ls.size())];
            char c0 = s[c.first];
            if ((!frac_log && c0 == 'I') || (frac_log && c0 == '#')) {
              l = c;
              break;
            }
          }
          s.insert(l.first, s.substr(l.first, l.second - l.first));
          break;
        }
        case 6: {    // remove a line (header lines preferred)
          if (ls.empty()) break;
          auto l = ls[pick(ls.size())];
          for (int tries = 0; tries < 8; ++tries) {
            auto c = ls[pick(ls.size())];
            if (s[c.first] == 'I' || s[c.first] == '#') {
              l = c;
              break;
            }
          }
          s.erase(l.first, l.second - l.first);
          break;
        }
        case 7: {    // swap two lines
          if (ls.size() < 2) break;
          size_t a = pick(ls.size()), b = pick(ls.size());
          if (a > b) std::swap(a, b);
          if (a == b) break;
          std::string la = s.substr(ls[a].first, ls[a].second - ls[a].first);
          std::string lb = s.substr(ls[b].first, ls[b].second - ls[b].first);
          s.replace(ls[b].first, lb.size(), la);
          s.replace(ls[a].first, la.size(), lb);
          break;
        }
        case 8: {    // garbage bytes
          size_t at = pick(s.size() + 1);
          std::string g;
          for (size_t k = 0, m = 1 + pick(12); k < m; ++k) g += static_cast<char>(rng() & 0xff);
          s.insert(at, g);
          break;
        }
        case 9: {    // a long line (above the default 1 MiB line cap) at a line start
          size_t at = ls.empty() ? 0 : ls[pick(ls.size())].first;
          s.insert(at, std::string((size_t(3) << 19) + pick(1 << 20), pick(2) ? '7' : ' ') + "\n");
          break;
        }
      }
    }
    return s;
  }

  std::string binary(std::string s)
  {
    int n_ops = 1 + static_cast<int>(pick(3));
    for (int op = 0; op < n_ops && !s.empty(); ++op) {
      switch (pick(4)) {
        case 0:
          for (int k = 0, m = 1 + static_cast<int>(pick(4)); k < m; ++k)
            s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
          break;
        case 1:
          s.resize(pick(s.size() + 1));
          break;
        case 2: {    // a special double at an 8-byte aligned offset
          const double d[] = {NAN,   INFINITY, -INFINITY, 1e308,   -1e308,
                              1e200, 1.5,      9.3e18,    4.9e-324};
          size_t at = (pick(s.size()) / 8) * 8;
          if (at + 8 <= s.size()) std::memcpy(&s[at], &d[pick(sizeof d / sizeof *d)], 8);
          break;
        }
        case 3: {    // a special int32 at a 4-byte aligned offset
          const int32_t v[] = {-1,      0,    0x7fffffff, static_cast<int32_t>(0x80000000u),
                               1 << 30, 65536};
          size_t at = (pick(s.size()) / 4) * 4;
          if (at + 4 <= s.size()) std::memcpy(&s[at], &v[pick(sizeof v / sizeof *v)], 4);
          break;
        }
      }
    }
    return s;
  }
};

// ------------------------------------------------------------------ running

struct Outcome {
  int status = -1;    // exit status, -1 if killed by a signal
  int signal = 0;
  long maxrss_kb = 0;
  std::string err;
};

Outcome run(const std::vector<std::string> &args, const fs::path &errfile)
{
  Outcome o;
  std::fflush(stdout);    // (the child's freopen would write our buffer a second time)
  pid_t pid = fork();
  if (pid == 0) {
    FILE *e = std::freopen(errfile.c_str(), "w", stderr);
    FILE *n = std::freopen("/dev/null", "w", stdout);
    (void) e;
    (void) n;
    struct rlimit as {
      kAddressSpace, kAddressSpace
    };
    setrlimit(RLIMIT_AS, &as);
    struct rlimit core {
      0, 0
    };
    setrlimit(RLIMIT_CORE, &core);
    alarm(kTimeLimit);    // pending alarms survive execv: SIGALRM on a hang
    std::vector<char *> av;
    for (const auto &a : args) av.push_back(const_cast<char *>(a.c_str()));
    av.push_back(nullptr);
    execv(av[0], av.data());
    _exit(127);
  }
  int st = 0;
  struct rusage ru {};
  wait4(pid, &st, 0, &ru);
  if (WIFEXITED(st))
    o.status = WEXITSTATUS(st);
  else if (WIFSIGNALED(st))
    o.signal = WTERMSIG(st);
  o.maxrss_kb = ru.ru_maxrss;
  o.err = read_all(errfile);
  return o;
}

// ------------------------------------------------------------------ output checks

// "nan" means "no value" in these documented (file prefix, column) places; `*` = any
// column. inf is never allowed, nor any non-finite value in the strain outputs.
const std::map<std::string, std::set<std::string>> kNanAllowed = {
    // shortening columns: nan without --wall (doc/analysis_fractures_faults.md)
    {"fractures_per_interval.csv", {"shear_share", "shortening_begin", "shortening_end"}},
    {"fracture_strain_correlation.csv", {"pearson", "spearman", "shortening_end"}},
    {"fracture_events.csv", {"shortening"}},
    {"peaks.csv", {"first_shortening", "last_shortening"}},
    {"frames.csv", {"shortening", "ref_shortening"}},
    // throw: nan without layer boundaries (a type column with two or more types)
    {"faults.csv", {"shortening", "throw", "dip_slip"}},
    {"fault_tracks.csv",
     {"birth_shortening", "death_shortening", "peak_shortening", "fracture_peak_shortening",
      "lag_shortening"}},
    {"fault_fractures.csv", {"shortening", "since_birth", "median_distance"}},
    {"fault_fracture_ratio.csv", {"ratio", "ci_lo", "ci_hi"}},
    {"summary.txt", {"*"}},    // free text repeating the documented nan values above
};

// nan, -nan, nan(...), inf, -inf, infinity (any case): what printf and iostreams write
bool nonfinite_token(std::string t, bool &is_nan)
{
  for (auto &c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
  is_nan = t == "nan" || t.rfind("nan(", 0) == 0;
  return is_nan || t == "inf" || t == "infinity";
}

std::vector<std::string> split(const std::string &s, char sep)
{
  std::vector<std::string> v;
  std::string t;
  std::istringstream in(s);
  while (std::getline(in, t, sep)) v.push_back(t);
  return v;
}

// Returns "" or what is wrong.
std::string check_text(const fs::path &p)
{
  const std::string name = p.filename().string();
  const std::set<std::string> *allowed = nullptr;
  for (const auto &kv : kNanAllowed)
    if (name.rfind(kv.first, 0) == 0) allowed = &kv.second;
  std::istringstream in(read_all(p));
  std::string line;
  std::vector<std::string> header;
  size_t lineno = 0;
  const bool csv = p.extension() == ".csv";
  while (std::getline(in, line)) {
    ++lineno;
    if (csv && header.empty() && line.find(',') != std::string::npos && line[0] != '#') {
      header = split(line, ',');
      continue;
    }
    std::vector<std::string> tok;
    if (csv)
      tok = split(line, ',');
    else {
      std::istringstream ls(line);
      std::string t;
      while (ls >> t) {
        // "text: value," style in summaries
        while (!t.empty() && (t.back() == ',' || t.back() == ')' || t.back() == ']')) t.pop_back();
        tok.push_back(t);
      }
    }
    for (size_t k = 0; k < tok.size(); ++k) {
      bool is_nan = false;
      if (!nonfinite_token(tok[k], is_nan)) continue;
      const std::string col = k < header.size() ? header[k] : "";
      bool ok = is_nan && tok[k] == "nan" && allowed &&
          (allowed->count("*") || (csv && allowed->count(col)));
      if (!ok)
        return p.string() + ":" + std::to_string(lineno) + ": non-finite value '" + tok[k] + "'" +
            (col.empty() ? "" : " in column " + col);
    }
  }
  return "";
}

// Float32/Float64 arrays of a raw-appended .vtu: all finite.
std::string check_vtu(const fs::path &p)
{
  std::string s = read_all(p);
  size_t app = s.find("<AppendedData encoding=\"raw\">");
  if (app == std::string::npos) return p.string() + ": no appended data";
  size_t base = s.find('_', app);
  if (base == std::string::npos) return p.string() + ": bad appended data";
  ++base;
  auto attr = [&](size_t pos, const std::string &n) -> std::string {
    size_t end = s.find('>', pos);
    size_t a = s.find(" " + n + "=\"", pos);
    if (a == std::string::npos || a > end) return "";
    a += n.size() + 3;
    return s.substr(a, s.find('"', a) - a);
  };
  for (size_t pos = s.find("<DataArray"); pos != std::string::npos && pos < app;
       pos = s.find("<DataArray", pos + 1)) {
    std::string type = attr(pos, "type"), off = attr(pos, "offset"), name = attr(pos, "Name");
    if (off.empty()) continue;
    size_t o = base + std::stoull(off);
    if (o + 8 > s.size()) return p.string() + ": array " + name + " beyond the end of the file";
    uint64_t nb;
    std::memcpy(&nb, s.data() + o, 8);
    if (o + 8 + nb > s.size()) return p.string() + ": array " + name + " truncated";
    const char *d = s.data() + o + 8;
    if (type == "Float32") {
      for (uint64_t i = 0; i + 4 <= nb; i += 4) {
        float v;
        std::memcpy(&v, d + i, 4);
        if (!std::isfinite(v)) return p.string() + ": non-finite Float32 in array " + name;
      }
    } else if (type == "Float64") {
      for (uint64_t i = 0; i + 8 <= nb; i += 8) {
        double v;
        std::memcpy(&v, d + i, 8);
        if (!std::isfinite(v))
          return p.string() + ": non-finite Float64 in array " + (name.empty() ? "Points" : name);
      }
    }
  }
  return "";
}

// fractures_per_interval.csv against fracture_events.csv.
std::string check_intervals(const fs::path &dir)
{
  std::ifstream in(dir / "fractures_per_interval.csv");
  std::ifstream ev(dir / "fracture_events.csv");
  if (!in || !ev) return "";
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<long long, long long>> iv;
  long long sum = 0;
  while (std::getline(in, line)) {
    auto f = split(line, ',');
    if (f.size() < 9) return "fractures_per_interval.csv: short row '" + line + "'";
    long long b = std::stoll(f[0]), e = std::stoll(f[1]), t = std::stoll(f[2]),
              te = std::stoll(f[3]), sh = std::stoll(f[4]), cum = std::stoll(f[7]);
    if (!(b < e))
      return "fractures_per_interval.csv: interval (" + f[0] + ", " + f[1] + "] is empty";
    if (!iv.empty() && b != iv.back().second)
      return "fractures_per_interval.csv: intervals not contiguous at " + f[0];
    if (t < 0 || te < 0 || sh < 0 || te + sh != t)
      return "fractures_per_interval.csv: bad counts '" + line + "'";
    sum += t;
    if (cum != sum)
      return "fractures_per_interval.csv: cumulative " + f[7] + " != " + std::to_string(sum);
    iv.emplace_back(b, e);
  }
  std::getline(ev, line);
  long long inside = 0;
  while (std::getline(ev, line)) {
    auto f = split(line, ',');
    if (f.size() < 2) return "fracture_events.csv: short row";
    long long step = std::stoll(f[0]), k = std::stoll(f[1]);
    // the intervals cover the steps of all events (doc: "enough intervals to contain" them)
    if (k < 0) return "fracture_events.csv: event at step " + f[0] + " is outside every interval";
    if (k >= static_cast<long long>(iv.size()))
      return "fracture_events.csv: event at step " + f[0] + " in interval " + f[1] + " of " +
          std::to_string(iv.size());
    bool in_k = (step > iv[k].first && step <= iv[k].second) || (k == 0 && step == iv[0].first);
    if (!in_k) return "fracture_events.csv: event at step " + f[0] + " not in its interval " + f[1];
    ++inside;
  }
  if (inside != sum)
    return "fracture counts " + std::to_string(sum) + " != " + std::to_string(inside) +
        " events in intervals";
  return "";
}

std::string check_outputs(const fs::path &out)
{
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return "";
  for (const auto &e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::string r;
    if (ext == ".vtu")
      r = check_vtu(e.path());
    else if (ext == ".csv" || ext == ".dump" || ext == ".txt" || ext == ".pvd")
      r = check_text(e.path());
    if (!r.empty()) return r;
  }
  return check_intervals(out);
}

}    // namespace

int main(int argc, char **argv)
{
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s EXE CORPUS_DIR WORK_DIR [MUTANTS_PER_SEED] [SECONDS]\n",
                 argv[0]);
    return 2;
  }
  const std::string exe = argv[1];
  const fs::path corpus = argv[2], work = argv[3];
  const int per_seed = argc > 4 ? std::atoi(argv[4]) : 40;
  const double budget = argc > 5 ? std::atof(argv[5]) : 100.0;
  fs::remove_all(work);
  fs::create_directories(work);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  std::vector<fs::path> seeds;
  for (const auto &e : fs::directory_iterator(corpus))
    if (e.is_regular_file()) seeds.push_back(e.path());
  std::sort(seeds.begin(), seeds.end());

  // a valid fracture log (for fractures --strain) and a strain dump made from a seed
  const fs::path good_log = work / "good_fractures.txt";
  std::string frac_seed;
  for (const auto &p : seeds)
    if (p.filename().string().rfind("frac_", 0) == 0) frac_seed = read_all(p);
  write_all(good_log, frac_seed);
  std::string strain_seed;
  {
    fs::path raw = work / "seed_raw.dump";
    write_all(raw, read_all(corpus / "text_strain_image").substr(1));
    Outcome o = run({exe, "strain", "--quiet", "--no-plots", "--no-vtu", "--out",
                     (work / "seed_strain").string(), raw.string()},
                    work / "seed.err");
    if (o.status != 0) {
      std::fprintf(stderr, "cannot make the strain-dump seed: %s\n", o.err.c_str());
      return 1;
    }
    std::vector<std::pair<long, fs::path>> dumps;    // particles.<step>.dump, in step order
    for (const auto &e : fs::directory_iterator(work / "seed_strain"))
      if (e.path().extension() == ".dump")
        dumps.emplace_back(std::stol(e.path().stem().extension().string().substr(1)), e.path());
    std::sort(dumps.begin(), dumps.end());
    for (const auto &d : dumps) strain_seed += read_all(d.second);    // frames of both increments
  }
  struct Seed {
    std::string name, body;
    int kind;    // 0 text dump, 1 gzip dump, 2 binary dump, 3 fracture log, 4 strain dump
  };
  std::vector<Seed> all;
  for (const auto &p : seeds) {
    std::string s = read_all(p), n = p.filename().string();
    if (n.rfind("frac_", 0) == 0)
      all.push_back({n, s, 3});
    else if (!s.empty())
      all.push_back({n, s.substr(1), static_cast<unsigned char>(s[0]) % 3});
  }
  all.push_back({"particles_strain_dump", strain_seed, 4});

  size_t runs = 0, failures = 0, exit0 = 0, exit1 = 0;
  long peak_rss = 0;
  bool stopped = false;
  auto check = [&](const std::string &what, const std::vector<std::string> &args,
                   const fs::path &input, const fs::path &out, const fs::path &errf) {
    Outcome o = run(args, errf);
    ++runs;
    peak_rss = std::max(peak_rss, o.maxrss_kb);
    std::string bad;
    if (o.signal == SIGALRM)
      bad = "timeout (> " + std::to_string(kTimeLimit) + " s)";
    else if (o.signal)
      bad = std::string("killed by signal ") + strsignal(o.signal);
    else if (o.maxrss_kb > kMaxRssKb)
      bad = "peak resident memory " + std::to_string(o.maxrss_kb / 1024) + " MB";
    else if (o.err.find("out of memory") != std::string::npos)
      bad = "out of memory";
    else if (o.status != 0 && o.status != 1)
      bad = "exit status " + std::to_string(o.status);
    else if (o.status == 1 && o.err.find(input.filename().string()) == std::string::npos)
      bad = "error message does not name the input file";
    else if (o.status == 0)
      bad = check_outputs(out);
    if (o.status == 0) ++exit0;
    if (o.status == 1) ++exit1;
    if (std::getenv("BGA_FUZZ_VERBOSE"))
      std::printf("%-50s exit %d%s %.150s\n", what.c_str(), o.status, o.signal ? " (signal)" : "",
                  o.status == 1 ? o.err.c_str() : "");
    if (!bad.empty()) {
      ++failures;
      fs::path keep =
          work / ("failure-" + std::to_string(failures) + "-" + input.filename().string());
      fs::copy_file(input, keep, fs::copy_options::overwrite_existing);
      std::string cmd;
      for (const auto &a : args) cmd += a + " ";
      std::printf("FAIL %s: %s\n  command: %s\n  input kept as %s\n  stderr: %.400s\n",
                  what.c_str(), bad.c_str(), cmd.c_str(), keep.c_str(), o.err.c_str());
    }
    std::error_code ec;
    fs::remove_all(out, ec);
  };

  const char *intervals[] = {nullptr, "1", "1000", "9223372036854775807"};
  for (size_t si = 0; si < all.size() && !stopped; ++si) {
    const Seed &sd = all[si];
    Mutator mu(0xB0D6 + 7919 * si);
    const std::string text = sd.kind == 1 ? gunzip(sd.body) : sd.body;
    for (int m = 0; m < per_seed; ++m) {
      if (elapsed() > budget) {
        stopped = true;
        break;
      }
      std::string data;
      if (sd.kind == 2)
        data = mu.binary(sd.body);
      else if (sd.kind == 1 && mu.pick(4) == 0)
        data = mu.binary(sd.body);    // corrupt the compressed bytes
      else if (sd.kind == 1)
        data = gzip(mu.text(text, false));
      else
        data = mu.text(sd.body, sd.kind == 3);
      const char *suffix[] = {".dump", ".dump.gz", ".bin", ".txt", ".dump"};
      fs::path in = work / (sd.name + "-" + std::to_string(m) + suffix[sd.kind]);
      write_all(in, data);
      fs::path out = work / "out", errf = work / "err.txt";
      const std::string tag = sd.name + " mutant " + std::to_string(m);
      if (sd.kind <= 2) {
        std::vector<std::string> a = {exe,          "strain", "--quiet",
                                      "--no-plots", "--out",  out.string()};
        if (m % 3 == 1) a.push_back("--2d");
        if (m % 4 == 2) a.push_back("--cumulative");
        a.push_back(in.string());
        check(tag + " (strain)", a, in, out, errf);
        if (m % 2 == 0)
          check(tag + " (faults --strain)",
                {exe, "faults", "--no-plots", "--strain", in.string(), "--out", out.string()}, in,
                out, errf);
      } else if (sd.kind == 3) {
        std::vector<std::string> a = {exe, "fractures", "--no-plots", "--out", out.string()};
        if (const char *iv = intervals[m % 4]) {
          a.push_back("--interval");
          a.push_back(iv);
        }
        a.push_back(in.string());
        check(tag + " (fractures)", a, in, out, errf);
      } else {
        check(tag + " (faults)",
              {exe, "faults", "--no-plots", "--strain", in.string(), "--fractures",
               good_log.string(), "--out", out.string()},
              in, out, errf);
        check(tag + " (fractures --strain)",
              {exe, "fractures", "--no-plots", "--strain", in.string(), "--out", out.string(),
               good_log.string()},
              in, out, errf);
      }
      std::error_code ec;
      fs::remove(in, ec);
    }
  }
  // Two deterministic large mutants: a 256 MiB line in a 260 KB gzip'ed dump and a
  // 64 MiB line in a fracture log (memory must stay far below the line length).
  if (!stopped) {
    std::string t = read_all(corpus / "text_strain_image").substr(1);
    size_t row = t.find("ITEM: ATOMS");
    row = t.find('\n', row) + 1;
    fs::path gz = work / "long_line.dump.gz";
    {
      std::string big;    // built in place: one 256 MiB buffer, freed before the run
      big.reserve((size_t(256) << 20) + t.size() + 1);
      big.append(t, 0, row)
          .append(size_t(256) << 20, '1')
          .append("\n")
          .append(t, row, std::string::npos);
      write_all(gz, gzip(big, 1));
    }
    check("256 MiB line (strain)",
          {exe, "strain", "--quiet", "--no-plots", "--out", (work / "out").string(), gz.string()},
          gz, work / "out", work / "err.txt");
    fs::remove(gz);
    fs::path lg = work / "long_line_fractures.txt";
    write_all(lg, frac_seed + std::string(size_t(64) << 20, '2') + "\n");
    check("64 MiB line (fractures)",
          {exe, "fractures", "--no-plots", "--out", (work / "out").string(), lg.string()}, lg,
          work / "out", work / "err.txt");
    fs::remove(lg);
  }
  std::printf("reliability fuzz: %zu runs (%zu exit 0, %zu exit 1) on %zu seeds in %.1f s, peak "
              "resident %ld MB, "
              "%zu failures%s\n",
              runs, exit0, exit1, all.size(), elapsed(), peak_rss / 1024, failures,
              stopped ? " (time budget reached, stopped early)" : "");
  if (exit0 == 0 || exit1 == 0) {
    std::printf("FAIL: the mutants never exercised both outcomes (exit 0 and exit 1)\n");
    return 1;
  }
  return failures ? 1 : 0;
}

// BONDGRAN roofline probe: what this machine can do per core, as the floor the
// bonded pair loop is compared with (bench/roofline/README.md).
//   triad     a[i] = b[i] + s c[i] over working sets from L2-sized to DRAM-sized
//             (STREAM's kernel and byte count: 24 bytes per element, write
//             allocation not counted), best of the repeats, in GB/s
//   flops     independent multiply-add chains in registers: scalar SSE2 (what
//             the default build of the styles uses), and 256-bit FMA (AVX2) and
//             512-bit FMA (AVX-512) where the CPU has them, in GFLOP/s
//   clock     cycles per second (a chain of dependent integer additions)
//   sqrt/div  throughput of independent scalar square roots and divisions (the
//             bond loop has one of each per bond), in ns per operation
// One thread, timed by its CPU time (CLOCK_THREAD_CPUTIME_ID). Output: CSV lines "metric,value,unit" on stdout.
// SPDX-License-Identifier: GPL-2.0-only

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

namespace {

// CPU time of this thread: on a shared machine the time the probe is
// descheduled does not count (its caches are still shared with the others)
double now()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

// keeps the compiler from dropping a result
volatile double sink;

// STREAM triad on arrays of n doubles, repeated so that each timing covers at
// least about 0.05 s; best bandwidth over `repeats` timings
double triad_gbs(std::size_t n, int repeats)
{
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  // passes per timing: enough bytes for a measurable time
  const std::size_t bytes = 24 * n;
  const int passes = (int) ((400u << 20) / bytes) + 1;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    const double t0 = now();
    for (int p = 0; p < passes; p++) {
      double *__restrict pa = a.data();
      const double *__restrict pb = b.data();
      const double *__restrict pc = c.data();
      for (std::size_t i = 0; i < n; i++) pa[i] = pb[i] + s * pc[i];
      // a dependency on the pass, so passes are not merged
      b[p % n] = a[(p * 7) % n];
    }
    const double t = now() - t0;
    const double gbs = (double) bytes * passes / t * 1e-9;
    if (gbs > best) best = gbs;
  }
  sink = a[n / 2];
  return best;
}

// Independent multiply-add chains in registers, written in assembly so that
// the compiler neither vectorises nor spills them: 12 chains of x = x * m + c,
// scalar SSE2 (mulsd + addsd: 2 flops), 256-bit FMA (vfmadd: 8 flops) and
// 512-bit FMA (16 flops) per chain and step. 12 chains cover the latency of
// the pipes (4 cycles and 2 pipes need at least 8 in flight).
#define CHAINS12(OP)                                                                               \
  __asm__ volatile(OP("0") OP("1") OP("2") OP("3") OP("4") OP("5") OP("6") OP("7") OP("8") OP("9")  \
                       OP("10") OP("11")                                                           \
                   : "+x"(x0), "+x"(x1), "+x"(x2), "+x"(x3), "+x"(x4), "+x"(x5), "+x"(x6),       \
                     "+x"(x7), "+x"(x8), "+x"(x9), "+x"(x10), "+x"(x11)                          \
                   : "x"(m), "x"(c))

#define SCALAR_OP(k) "mulsd %12, %" k "\n\taddsd %13, %" k "\n\t"
double scalar_gflops(int repeats)
{
  const long iters = 50000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    double x0 = 1.0, x1 = 1.1, x2 = 1.2, x3 = 1.3, x4 = 1.4, x5 = 1.5, x6 = 1.6, x7 = 1.7,
           x8 = 1.8, x9 = 1.9, x10 = 2.0, x11 = 2.1;
    const double m = 0.999999, c = 1e-7;
    const double t0 = now();
    for (long i = 0; i < iters; i++) CHAINS12(SCALAR_OP);
    const double t = now() - t0;
    sink = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11;
    const double g = 2.0 * 12 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}

#if defined(__GNUC__) && defined(__x86_64__)
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

#define FMA256_OP(k) "vfmadd132pd %12, %13, %" k "\n\t"
__attribute__((target("avx2,fma"))) double fma256_gflops(int repeats)
{
  const long iters = 50000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    v4d x0 = {1.0, 1.1, 1.2, 1.3}, x1 = x0 + 0.01, x2 = x0 + 0.02, x3 = x0 + 0.03,
        x4 = x0 + 0.04, x5 = x0 + 0.05, x6 = x0 + 0.06, x7 = x0 + 0.07, x8 = x0 + 0.08,
        x9 = x0 + 0.09, x10 = x0 + 0.10, x11 = x0 + 0.11;
    const v4d m = {0.999999, 0.999999, 0.999999, 0.999999}, c = {1e-7, 1e-7, 1e-7, 1e-7};
    const double t0 = now();
    for (long i = 0; i < iters; i++) CHAINS12(FMA256_OP);
    const double t = now() - t0;
    const v4d s = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11;
    sink = s[0] + s[3];
    const double g = 8.0 * 12 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}

#define FMA512_OP(k) "vfmadd132pd %12, %13, %" k "\n\t"
__attribute__((target("avx512f"))) double fma512_gflops(int repeats)
{
  const long iters = 50000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    v8d x0 = {1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7}, x1 = x0 + 0.01, x2 = x0 + 0.02,
        x3 = x0 + 0.03, x4 = x0 + 0.04, x5 = x0 + 0.05, x6 = x0 + 0.06, x7 = x0 + 0.07,
        x8 = x0 + 0.08, x9 = x0 + 0.09, x10 = x0 + 0.10, x11 = x0 + 0.11;
    v8d m = x0 * 0.0 + 0.999999, c = x0 * 0.0 + 1e-7;
    const double t0 = now();
    for (long i = 0; i < iters; i++) CHAINS12(FMA512_OP);
    const double t = now() - t0;
    const v8d s = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11;
    sink = s[0] + s[7];
    const double g = 16.0 * 12 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}
#endif

// clock rate: a chain of dependent integer additions retires one per cycle
double clock_ghz(int repeats)
{
  const long iters = 200000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    unsigned long x = 1;
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
      // 4 dependent adds per iteration (the loop's own counter runs beside them)
      __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
    }
    const double t = now() - t0;
    sink = (double) x;
    const double g = 4.0 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}

// throughput of independent scalar square roots (div = false) or divisions:
// 8 independent chains, ns per operation
double sqrt_div_ns(bool div, int repeats)
{
  const long iters = 10000000;
  double best = 1e300;
  for (int r = 0; r < repeats; r++) {
    double x[8];
    for (int k = 0; k < 8; k++) x[k] = 2.0 + 0.1 * k;
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
      if (div) {
        // x -> 1/x + 1.5 stays in [1.5, 2.2]: one division per chain and step
        for (int k = 0; k < 8; k++) x[k] = 1.0 / x[k] + 1.5;
      } else {
        // x -> sqrt(x) + 1 stays near 2.6
        for (int k = 0; k < 8; k++) x[k] = std::sqrt(x[k]) + 1.0;
      }
      __asm__ volatile("" : "+x"(x[0]), "+x"(x[1]), "+x"(x[2]), "+x"(x[3]), "+x"(x[4]),
                       "+x"(x[5]), "+x"(x[6]), "+x"(x[7]));
    }
    const double t = now() - t0;
    double s = 0.0;
    for (int k = 0; k < 8; k++) s += x[k];
    sink = s;
    const double ns = t / (8.0 * iters) * 1e9;
    if (ns < best) best = ns;
  }
  return best;
}

}    // namespace

int main(int argc, char **argv)
{
  const int repeats = (argc > 1) ? std::atoi(argv[1]) : 5;
  std::printf("metric,value,unit\n");
  // working sets (3 arrays): L2-resident, a bonded loop's size (a few MB: the
  // history of 60,000 bonds is 4.3 MB), beyond any cache
  const std::size_t sizes_kb[] = {384, 3072, 8192, 24576, 786432};
  for (std::size_t kb : sizes_kb) {
    const std::size_t n = kb * 1024 / 24;
    std::printf("triad_%zukB,%.2f,GB/s\n", kb, triad_gbs(n, repeats));
    std::fflush(stdout);
  }
  std::printf("peak_scalar_mul_add,%.2f,GFLOP/s\n", scalar_gflops(repeats));
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    std::printf("peak_fma256,%.2f,GFLOP/s\n", fma256_gflops(repeats));
  if (__builtin_cpu_supports("avx512f"))
    std::printf("peak_fma512,%.2f,GFLOP/s\n", fma512_gflops(repeats));
#endif
  std::printf("clock,%.2f,GHz\n", clock_ghz(repeats));
  std::printf("sqrt_throughput,%.3f,ns/op\n", sqrt_div_ns(false, repeats));
  std::printf("div_throughput,%.3f,ns/op\n", sqrt_div_ns(true, repeats));
  return 0;
}

// BONDGRAN roofline probe: what this machine can do per core, as the floor the
// bonded pair loop is compared with (bench/roofline/README.md).
//   triad     a[i] = b[i] + s c[i] over working sets from L2-sized to DRAM-sized
//             (STREAM's kernel and byte count: 24 bytes per element, write
//             allocation not counted), best of the repeats, in GB/s
//   flops     independent multiply-add chains in registers: scalar SSE2 (what
//             the default build of the styles uses), and 256-bit FMA (AVX2) and
//             512-bit FMA (AVX-512) where the CPU has them, in GFLOP/s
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

// 16 independent chains x = x * m + c (a multiply and an add: 2 flops each)
// in scalar double precision
double scalar_gflops(int repeats)
{
  const long iters = 20000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    double x[16];
    for (int k = 0; k < 16; k++) x[k] = 1.0 + 1e-3 * k;
    const double m = 0.999999, c = 1e-7;
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
#pragma GCC unroll 16
      for (int k = 0; k < 16; k++) x[k] = x[k] * m + c;
      // keep the chains in registers and the loop from being vectorised
      __asm__ volatile("" : "+x"(x[0]), "+x"(x[1]), "+x"(x[2]), "+x"(x[3]), "+x"(x[4]),
                       "+x"(x[5]), "+x"(x[6]), "+x"(x[7]));
      __asm__ volatile("" : "+x"(x[8]), "+x"(x[9]), "+x"(x[10]), "+x"(x[11]), "+x"(x[12]),
                       "+x"(x[13]), "+x"(x[14]), "+x"(x[15]));
    }
    const double t = now() - t0;
    double s = 0.0;
    for (int k = 0; k < 16; k++) s += x[k];
    sink = s;
    const double g = 2.0 * 16 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}

#if defined(__GNUC__) && defined(__x86_64__)
// the same with fused multiply-adds on vectors of W doubles (target attributes:
// the probe itself is built for generic x86-64)

typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

__attribute__((target("avx2,fma"))) double fma256_gflops(int repeats)
{
  const long iters = 20000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    v4d x[12];
    for (int k = 0; k < 12; k++) x[k] = (v4d){1.0, 1.1, 1.2, 1.3} + 1e-3 * k;
    const v4d m = {0.999999, 0.999999, 0.999999, 0.999999}, c = {1e-7, 1e-7, 1e-7, 1e-7};
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
#pragma GCC unroll 12
      for (int k = 0; k < 12; k++) x[k] = __builtin_ia32_vfmaddpd256(x[k], m, c);
      __asm__ volatile("" : "+x"(x[0]), "+x"(x[1]), "+x"(x[2]), "+x"(x[3]), "+x"(x[4]),
                       "+x"(x[5]));
      __asm__ volatile("" : "+x"(x[6]), "+x"(x[7]), "+x"(x[8]), "+x"(x[9]), "+x"(x[10]),
                       "+x"(x[11]));
    }
    const double t = now() - t0;
    double s = 0.0;
    for (int k = 0; k < 12; k++) s += x[k][0] + x[k][3];
    sink = s;
    const double g = 2.0 * 4 * 12 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}

__attribute__((target("avx512f"))) double fma512_gflops(int repeats)
{
  const long iters = 20000000;
  double best = 0.0;
  for (int r = 0; r < repeats; r++) {
    v8d x[12];
    for (int k = 0; k < 12; k++) x[k] = (v8d){1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7} + 1e-3 * k;
    v8d m, c;
    for (int l = 0; l < 8; l++) {
      m[l] = 0.999999;
      c[l] = 1e-7;
    }
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
#pragma GCC unroll 12
      for (int k = 0; k < 12; k++)
        x[k] = __builtin_ia32_vfmaddpd512_mask(x[k], m, c, (unsigned char) 0xff, 4);
      __asm__ volatile("" : "+v"(x[0]), "+v"(x[1]), "+v"(x[2]), "+v"(x[3]), "+v"(x[4]),
                       "+v"(x[5]));
      __asm__ volatile("" : "+v"(x[6]), "+v"(x[7]), "+v"(x[8]), "+v"(x[9]), "+v"(x[10]),
                       "+v"(x[11]));
    }
    const double t = now() - t0;
    double s = 0.0;
    for (int k = 0; k < 12; k++) s += x[k][0] + x[k][7];
    sink = s;
    const double g = 2.0 * 8 * 12 * iters / t * 1e-9;
    if (g > best) best = g;
  }
  return best;
}
#endif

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
  std::printf("sqrt_throughput,%.3f,ns/op\n", sqrt_div_ns(false, repeats));
  std::printf("div_throughput,%.3f,ns/op\n", sqrt_div_ns(true, repeats));
  return 0;
}

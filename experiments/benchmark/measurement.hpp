// The benchmark's readings: wall and CPU time per call (medians of batches), CPU time of each
// OpenMP thread, peak resident memory, the load average. On a shared machine the wall time
// includes the time other jobs held the core, so per-core rates use CPU time.
#pragma once

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#ifdef MOLSPH_HAVE_OPENMP
#include <omp.h>
#endif

namespace molsph::bench {

using Clock = std::chrono::steady_clock;

inline std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const auto comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

inline void set_threads(int threads) {
#ifdef MOLSPH_HAVE_OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

inline std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

inline long vm_hwm_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

/// CPU seconds of this process (all its threads).
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU seconds of each thread of the OpenMP team (index = thread number), read inside a
/// parallel region: libgomp keeps the same pool of threads from region to region.
inline std::vector<double> team_cpu_seconds() {
#ifdef MOLSPH_HAVE_OPENMP
  std::vector<double> t(static_cast<std::size_t>(omp_get_max_threads()), 0.0);
#pragma omp parallel
  {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    t[static_cast<std::size_t>(omp_get_thread_num())] =
        static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return t;
#else
  return {0.0};
#endif
}

/// Wall and CPU seconds. On a shared machine the wall time includes the time other jobs held
/// the core; the CPU time of a 1-thread measurement does not, so "per core" rates use it.
struct Timing {
  double wall = 0, cpu = 0;
};

inline double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Medians (wall and CPU, separately) per call of f over batches lasting about `seconds` in
/// total, at least 3 calls.
template <class F>
Timing time_per_call(F&& f, double seconds) {
  f();  // warm-up (first-touch allocations, caches)
  std::vector<double> wall, cpu;
  const auto start = Clock::now();
  while (wall.size() < 3 || std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    f();
    cpu.push_back(cpu_seconds() - c0);
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (wall.size() > 2000) break;
  }
  return {median(wall), median(cpu)};
}

}  // namespace molsph::bench

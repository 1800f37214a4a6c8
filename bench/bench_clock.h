// Process CPU time and peak RSS for the benchmarks' comment lines (CPU time is the steadier figure when other
// processes share the cores: wall time also counts the time they held them).
#pragma once
#include <sys/resource.h>
#include <time.h>

namespace sfa::bench {

inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

inline double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace sfa::bench

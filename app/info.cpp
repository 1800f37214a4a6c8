// `sfa info`: what this build is and what it will use (threads, SIMD), for bug reports and benchmarks.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <omp.h>
#include <cstdio>

#include "app/commands.h"

namespace sfa {
void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print the build configuration: version, threads, SIMD, libraries");
  cmd->callback([] {
    std::printf("sfa %s (git %s)\n", SFA_VERSION, SFA_GIT_REV);
    std::printf("openmp_max_threads %d\n", omp_get_max_threads());
    std::printf("eigen %d.%d.%d simd %s\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
                Eigen::SimdInstructionSetsInUse());
#ifdef NDEBUG
    std::printf("build release\n");
#else
    std::printf("build debug\n");
#endif
  });
}
}  // namespace sfa

#!/usr/bin/env bash
# Set up (deps + build) if needed, then run every GoogleTest suite through ctest.
#   scripts/test.sh [ctest args]             Release build in build/
#   scripts/test.sh --sanitize [ctest args]  ASan + UBSan build in build-sanitize/ (-O1 -g), whole suite; any
#                                            sanitizer report fails its test (halt_on_error, no UB recovery)
# Sanitizer status (issue 14): the whole suite ran clean at d36f958 (2026-12-15, quiet 2-core machine):
#   `SFA_JOBS=2 scripts/test.sh --sanitize` from an empty build-sanitize/ (ccache warm from earlier sanitizer
#   builds): 480 tests, 479 passed, 1 skipped by design (DatagenJobChild.RunFromEnvironment, the child half of a
#   kill-and-resume test), no ASan/UBSan/LSan report; 454.6 s of tests, 18 min 59 s in all (about 11 min of build).
#   Again at 5ed5d19 (the mmap buffer cache; under ASan large buffers come from malloc so they stay checked),
#   incremental build-sanitize/: 488 tests, 487 passed, the same 1 skipped, no report; 247.9 s of tests, 6 min 11 s.
#   A cold build (no ccache) of the sanitized tree takes much longer: 712 s for 6 targets alone at 2cc2b7d.
#   The slowest under the sanitizers: Overfit.AggregationNetLearnsFourSamples 184 s, TrainerTest.SameSeed... 48 s.
#   LSan suppressions for HDF5's error-path leaks: scripts/lsan.supp. Earlier, suite by suite (defaef0..2cc2b7d),
#   the checkpoint mutation test found HDF5's wild free on a damaged dense group, now avoided in
#   core::h5::child_names.
#   Stale objects are a trap: after a rebase that changes headers, an interrupted build can leave too little
#   rebuilt (layout mismatches between old objects and new headers crash tests in ways that are not code defects).
#   Rebuild with `cmake --build build-sanitize --clean-first` then.
#   The sanitizer build has no -march=native, so AVX-512 code (tensor/gemm.cpp's micro-kernel, nn/kernels/
#   sparse_gemm.cpp's fused kernels) is compiled out there. Those were checked in a separate tree at 3bdd2cc:
#   the same flags plus -march=native (build-asan-native/), test_nn_sparse (24 tests) and test_models
#   'Generative*:Sparse*' (14) clean; it found a dangling reference in a test (fixed), none in the kernels.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  SFA_NO_BUILD=1 bash scripts/setup.sh
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DSFA_SANITIZE=ON -DSFA_BUILD_BENCH=OFF \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache >/dev/null
  nice cmake --build build-sanitize -j "${SFA_JOBS:-$(nproc)}"
  cd build-sanitize
  export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/../scripts/lsan.supp}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  ctest --output-on-failure --timeout 1800 -j "${SFA_JOBS:-$(nproc)}" "$@"
  exit
fi
bash scripts/setup.sh
cd build
ctest --output-on-failure -j "${SFA_JOBS:-$(nproc)}" "$@"

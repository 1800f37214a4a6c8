#!/usr/bin/env bash
# Set up (deps + build) if needed, then run every GoogleTest suite through ctest.
#   scripts/test.sh [ctest args]             Release build in build/
#   scripts/test.sh --sanitize [ctest args]  ASan + UBSan build in build-sanitize/ (-O1 -g), whole suite; any
#                                            sanitizer report fails its test (halt_on_error, no UB recovery)
# Sanitizer status (issue 14, 2026-12-15, on the shared 2-core dev machine, -j1 at nice 19 beside three trainings,
# so the times are wall clock on a fraction of one core):
#   clean: test_core (16 tests), test_tensor (72, 31 s), test_nn_core (37, 6 s; its checkpoint mutation test found
#   HDF5's wild free on a damaged dense group, now avoided in core::h5::child_names), test_datagen_objects and
#   test_datagen_dataset (the earlier run; LSan suppressions for HDF5's error-path leaks in scripts/lsan.supp).
#   not yet run under it: test_nn_conv, _nn_point, _nn_sparse, _datagen_procedural, _sim, _render, _episodes,
#   _models, _train, _infer, _cli — the build did not get that far in the session: 43 min for the first 56% (every
#   library but half of infer/; infer/heuristic_perception.cpp alone 25 min), then 2-15 min per test binary.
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

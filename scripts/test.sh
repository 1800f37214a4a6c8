#!/usr/bin/env bash
# Set up (deps + build) if needed, then run every GoogleTest suite through ctest.
#   scripts/test.sh [ctest args]             Release build in build/
#   scripts/test.sh --sanitize [ctest args]  ASan + UBSan build in build-sanitize/ (-O1 -g), whole suite; any
#                                            sanitizer report fails its test (halt_on_error, no UB recovery)
# Sanitizer status (issue 14, 2026-12-15, commit defaef0, on the shared 2-core dev machine, -j1 at nice 19 beside
# the lead's trainings and evals: at load 5-6.5 a compile got 2-3% of a core, so these are wall-clock times):
#   clean: test_core (16 tests), test_tensor (72, 31 s), test_nn_core (37, 6 s; its checkpoint mutation test found
#   HDF5's wild free on a damaged dense group, now avoided in core::h5::child_names), test_datagen_objects and
#   test_datagen_dataset (the earlier run; LSan suppressions for HDF5's error-path leaks in scripts/lsan.supp);
#   test_nn_conv (29 tests, built in 112 s, run 4 s), test_nn_point (26; 37 s, 1 s), test_nn_sparse (16; 20 s, 1 s),
#   test_datagen_procedural (9 run, its 3 ObjectsCli tests skip without the sanitized sfa; 19 min with its three
#   libraries, run 33 s), test_datagen_sim (12; test files as one unit 102 s, run 7 s), test_datagen_render (24 of
#   25; 206 s, run 138 s; Inspect.CommandWrites... needs the sanitized sfa binary),
#   test_datagen_episodes (19; its libraries dataset + episodes 987 s + 79 s, test files 590 s, run 29 s),
#   test_models (43; libraries 465 s, run 242 s, the slowest: Nets.AggregationNetOverfitsFourVolumes 99 s).
#   test_train (31 of 32; library 184 s, run 219 s; TrainerTest.CommandReportsBadInput needs the sanitized sfa).
#   At 2cc2b7d (2026-12-15 15:10-15:30, quiet machine, -j2: `cmake --build build-sanitize --clean-first --target
#   sfa test_infer test_cli test_datagen_procedural test_datagen_render test_train` 712 s): test_infer (64 tests,
#   92 s), test_cli (8; 11 s; Cli.InfoReportsThreadsAndSimd expected "build release" — a test fix, now checked
#   against NDEBUG), and the 5 tests above that call sfa (ObjectsCli x3, Inspect.CommandWrites...,
#   TrainerTest.CommandReportsBadInput): clean, no sanitizer report. So every suite has run clean, suite by suite
#   across defaef0..2cc2b7d; one whole `scripts/test.sh --sanitize` at a single commit is still to be run.
#   (the sim/render/episodes/models test files and the dataset/episodes/models/train libraries were compiled by
#   hand, one translation unit per suite or library with CMake's flags, to cut header parsing on the starved cores.)
#   Stale objects are a trap here: after a rebase, make rebuilt too little (an interrupted build leaves
#   compiler_depend.make without header dependencies), and objects built before 56b226c / ModelConfig's push_head
#   crashed test_datagen_episodes (in gtest's printer) and test_models (~JointNet) with layout mismatches between
#   old objects and new headers, not code defects: both ran clean once their libraries were rebuilt. Rebuild with
#   `cmake --build build-sanitize --clean-first` after a rebase that changes headers.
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

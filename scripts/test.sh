#!/usr/bin/env bash
# Set up (deps + build) if needed, then run every GoogleTest suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd build
ctest --output-on-failure -j "${SFA_JOBS:-$(nproc)}" "$@"

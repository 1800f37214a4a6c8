#!/usr/bin/env bash
# Install the Debian packages sfa needs (only when one is missing), then configure and build into build/.
#   scripts/setup.sh            # deps + Release build
#   SFA_NO_BUILD=1 scripts/setup.sh   # deps only
#   SFA_BENCH_DEPS=1 scripts/setup.sh # also OpenBLAS and PyTorch, used only by scripts/bench.sh and fixture scripts
set -euo pipefail
cd "$(dirname "$0")/.."

PKGS=(build-essential cmake git pkg-config
      libeigen3-dev libhdf5-dev libbullet-dev liburdfdom-dev liburdfdom-tools libpcl-dev
      libyaml-cpp-dev libcli11-dev libtinyobjloader-dev libstb-dev libgtest-dev libopenblas-dev libjsoncpp-dev)
if [[ "${SFA_BENCH_DEPS:-0}" == 1 ]]; then
  PKGS+=(python3-torch python3-numpy python3-h5py)
fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if (( ${#missing[@]} )); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  # With recommends, as the configuration this project is tested with was installed.
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "setup: all Debian packages present"
fi

[[ "${SFA_NO_BUILD:-0}" == 1 ]] && exit 0
JOBS=${SFA_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS"
echo "setup: built build/sfa"

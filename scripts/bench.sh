#!/usr/bin/env bash
# Benchmarks (not tests). Each prints BENCH lines comparing sfa with a reference measured in the same run.
#   scripts/bench.sh gemm      sfa matmul vs OpenBLAS cblas_sgemm, 256..2048, 2 threads
#   scripts/bench.sh pt        PointTransformerBlock fwd+bwd, C = 32 and 128, n = 2048, k = 16, vs PyTorch
#   scripts/bench.sh conv3d    Conv3d 3x3x3 fwd+bwd, batch 1, 48^3 and 96^3, 21->16 and 32->32, vs PyTorch (both
#                              through autograd with fresh tensors; a second line: sfa's kernels alone)
#   scripts/bench.sh observe   4 views 256x256 render + fusion + normals + FPS + voxels of a 3-part object (obs/s)
#   scripts/bench.sh datagen   sfa datagen runs with the cpu-small and paper presets: steps/s and MB per episode
#   scripts/bench.sh train     training step (fwd+bwd+AdamW) samples/s per net, cpu-small vs PyTorch, and paper
#   scripts/bench.sh sparse    sparse 3x3x3 conv vs sfa dense vs PyTorch dense on real V_t (48^3, 96^3), and the
#                              paper-preset training step of each volume net, backend sparse vs dense
#   scripts/bench.sh infer     seconds per interaction step of the learned loop, cpu-small and paper presets
#   scripts/bench.sh real_objects  load + push of the real PartNet-Mobility objects vs procedural ones (ms, ratio)
#   scripts/bench.sh all       every benchmark below
# Builds build/bench/* first (Release, -O3 -march=native). Threads: SFA_THREADS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
SFA_BENCH_DEPS=1 SFA_NO_BUILD=1 bash scripts/setup.sh >/dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
THREADS=${SFA_THREADS:-2}
export OMP_NUM_THREADS=$THREADS OMP_WAIT_POLICY=PASSIVE

run_gemm() {
  cmake --build build -j 2 --target bench_gemm >/dev/null
  # OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE pin OpenBLAS to an older kernel on this machine; they are unset for
  # this process only (only the OpenBLAS reference reads them). bench_gemm prints the kernel OpenBLAS chose.
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=$THREADS OPENBLAS_VERBOSE=2 \
    build/bench/bench_gemm --threads "$THREADS"
}

# One PointTransformerBlock forward+backward (float32, train mode, kNN included) in sfa (bench/bench_pt.cpp) and
# in plain PyTorch (bench/torch_pt.py, the fixture script's reference block), same threads, medians of 10 runs.
# Also prints (as comments) the kNN timing against PCL's KdTreeFLANN and the CPU-time ratio, which is the
# steadier figure when other processes share the cores.
run_pt() {
  cmake --build build -j 2 --target bench_pt >/dev/null
  build/bench/bench_pt --knn --threads "$THREADS" | sed 's/^/# /'
  local c sfa torch
  for c in 32 128; do
    sfa=$(build/bench/bench_pt --channels "$c" --threads "$THREADS" | grep '^sfa_s=')
    torch=$(/usr/bin/python3 bench/torch_pt.py --channels "$c" --threads "$THREADS" | grep '^torch_s=')
    awk -v c="$c" -v a="$sfa" -v b="$torch" 'BEGIN {
      split(a, x, /[ =]/); split(b, y, /[ =]/);   # x: sfa_s, cpu_s, peak_rss_mb values at 2, 4, 6
      printf "BENCH pt-block-c%s sfa_s=%s torch_s=%s speedup=%.2f peak_rss_mb=%s\n", c, x[2], y[2], y[2] / x[2], x[6];
      printf "# pt-block-c%s cpu: sfa_cpu_s=%s torch_cpu_s=%s cpu_speedup=%.2f torch_peak_rss_mb=%s\n", c, x[4], y[4], y[4] / x[4], y[6] }'
  done
}

# Conv3d 3x3x3 (stride 1, pad 1, bias) forward + backward, batch 1, in sfa (bench/bench_conv3d.cpp, the kernels
# behind nn::conv3d) and PyTorch (bench/torch_conv3d.py), same threads; best of 5 runs after a warm-up. The comment
# line gives process CPU times, the steadier figure when other processes share the cores.
run_conv3d() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build} res cfg sfa torch  # another build dir: SFA_BENCH_BUILD_DIR
  cmake --build "$bdir" -j 2 --target bench_conv3d >/dev/null
  for res in 48 96; do
    for cfg in "21 16" "32 32"; do
      set -- $cfg
      sfa=$("$bdir"/bench/bench_conv3d --res "$res" --cin "$1" --cout "$2" --reps 5 | grep '^sfa_s=')
      torch=$(/usr/bin/python3 bench/torch_conv3d.py --res "$res" --cin "$1" --cout "$2" --reps 5 \
              --threads "$THREADS" | grep '^torch_s=')
      # Headline: both through autograd with fresh tensors; second line: sfa's kernels alone on preallocated buffers.
      awk -v n="conv3d-$res-$1-$2" -v a="$sfa" -v b="$torch" 'BEGIN {
        split(a, x, /[ =]/); split(b, y, /[ =]/);  # x: sfa_s cpu_s sfa_gflops kernel_s kernel_cpu_s rss at 2..12
        printf "BENCH %s sfa_s=%s torch_s=%s speedup=%.2f sfa_gflops=%s peak_rss_mb=%s (both through autograd, fresh tensors)\n", n, x[2], y[2], y[2] / x[2], x[6], x[12];
        printf "BENCH %s-kernels sfa_kernel_s=%s torch_s=%s speedup=%.2f (sfa kernels alone, preallocated buffers)\n", n, x[8], y[2], y[2] / x[8];
        printf "# %s cpu: sfa_cpu_s=%s torch_cpu_s=%s cpu_speedup=%.2f torch_peak_rss_mb=%s\n", n, x[4], y[4], y[4] / x[4], y[6] }'
    done
  done
}

# Datagen observations (bench/bench_observe.cpp): rasterise K = 4 views at 256x256 of a built-in 3-part cabinet,
# fuse, voxel-downsample, PCL normals, FPS to 2048, sparse voxels; a sequential and a concurrent (one observation
# per thread) BENCH line with the per-stage split, and the FPS comparison PCL vs fast. SFA_OBSERVE_OBJECT=DIR
# benchmarks a PartNet-Mobility-layout folder instead.
run_observe() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build}
  cmake --build "$bdir" -j 2 --target bench_observe >/dev/null
  "$bdir"/bench/bench_observe --views 4 --res 256 --steps 60 ${SFA_OBSERVE_OBJECT:+--object "$SFA_OBSERVE_OBJECT"}
}

# Whole datagen runs (bench/bench_datagen.cpp): procedural:train objects, episodes, shards and merge, with
# configs/datagen/cpu-small.yaml (24 episodes) and paper.yaml (6 episodes). Goal: >= 10 steps/s for cpu-small on
# 2 cores, < 2 MB per episode.
run_datagen() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build}
  cmake --build "$bdir" -j 2 --target bench_datagen >/dev/null
  "$bdir"/bench/bench_datagen --configs configs/datagen --threads "$THREADS"
}

# One training step (forward + the trainer's loss + backward + AdamW) per net in sfa (bench/bench_train.cpp) and in
# PyTorch (bench/torch_train.py, same architecture from the same preset YAML, same batch), same threads. The
# headline `speedup` of the point nets is against the fair reference (sfa's algorithm in PyTorch: one kNN per
# level, FPS vectorised over the batch); `speedup_vs_as_written` against the reference's own algorithm (a kNN per
# layer, full-sort kNN in grouping and interpolation, FPS one cloud at a time). The cpu-small preset is compared
# with PyTorch; the paper preset is timed in sfa only (the 96^3 U-Net would take minutes per step in PyTorch). The
# comment line gives process-CPU rates, steadier under load.
run_train() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build} net sfa torch written reps
  cmake --build "$bdir" -j 2 --target bench_train >/dev/null
  for net in hold push aggregation joint; do
    sfa=$("$bdir"/bench/bench_train --net "$net" --preset configs/models/cpu-small.yaml --reps 3 --threads "$THREADS" |
          grep '^sfa_samples_per_s=')
    torch=$(/usr/bin/python3 bench/torch_train.py --net "$net" --preset configs/models/cpu-small.yaml --reps 3 \
            --threads "$THREADS" --reference fair | grep '^torch_samples_per_s=')
    written=$torch
    case "$net" in hold|push)
      written=$(/usr/bin/python3 bench/torch_train.py --net "$net" --preset configs/models/cpu-small.yaml --reps 3 \
                --threads "$THREADS" --reference as-written | grep '^torch_samples_per_s=') ;;
    esac
    awk -v n="train-$net-cpu-small" -v a="$sfa" -v b="$torch" -v c="$written" 'BEGIN {
      split(a, x, /[ =]/); split(b, y, /[ =]/); split(c, z, /[ =]/);  # sfa, cpu, rss at 2 4 6
      printf "BENCH %s sfa_samples_per_s=%s torch_samples_per_s=%s speedup=%.2f torch_as_written_samples_per_s=%s speedup_vs_as_written=%.2f peak_rss_mb=%s\n", n, x[2], y[2], x[2] / y[2], z[2], x[2] / z[2], x[6];
      printf "# %s cpu: sfa_cpu_samples_per_s=%s torch_cpu_samples_per_s=%s cpu_speedup=%.2f torch_peak_rss_mb=%s\n", n, x[4], y[4], x[4] / y[4], y[6] }'
  done
  for net in hold push aggregation joint; do
    case "$net" in aggregation|joint) reps=1 ;; *) reps=3 ;; esac  # a 96^3 U-Net step takes long
    sfa=$("$bdir"/bench/bench_train --net "$net" --preset configs/models/paper.yaml --batch 1 --reps "$reps" \
          --threads "$THREADS" | grep '^sfa_samples_per_s=')
    awk -v n="train-$net-paper" -v a="$sfa" 'BEGIN { split(a, x, /[ =]/);
      printf "BENCH %s sfa_samples_per_s=%s torch_samples_per_s=n/a speedup=n/a peak_rss_mb=%s\n", n, x[2], x[6] }'
  done
}

# Sparse convolution (bench/bench_sparse.cpp) on the occupied voxels of V_1 of a datagen file: 48^3 from the
# cpu-small datagen preset, 96^3 from the paper preset (files made once under $SFA_SPARSE_DATA, default /tmp), one
# 3x3x3 conv 32->32 forward + backward through autograd: sparse vs sfa dense (same process) vs PyTorch dense
# (bench/torch_conv3d.py, same layer and threads). sparse_s excludes the kernel-map build (a map serves every conv
# of its level); map_s is printed beside it. Then one paper-preset training step of each volume net, batch 1,
# dense vs sparse backend in the same process. Comment lines: the aggregation / joint nets' site coverage per margin.
run_sparse() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build} dir=${SFA_SPARSE_DATA:-/tmp} res file sfa torch net
  cmake --build "$bdir" -j 2 --target sfa bench_sparse >/dev/null
  for res in 48 96; do
    file="$dir/sfa_sparse_bench_$res.h5"
    # A file of an older dataset format (or a damaged one) is made again.
    if [[ -f "$file" ]] && ! "$bdir"/bench/bench_sparse --coverage --data "$file" --res "$res" >/dev/null 2>&1; then
      rm -f "$file"
    fi
    if [[ ! -f "$file" ]]; then
      local preset=cpu-small; [[ $res == 96 ]] && preset=paper
      "$bdir"/sfa datagen --config "configs/datagen/$preset.yaml" --objects procedural:train --count 4 \
        --seed 1 --out "$file" >/dev/null
    fi
    "$bdir"/bench/bench_sparse --coverage --data "$file" --res "$res" | sed "s/^/# sparse-sites res=$res /"
    sfa=$("$bdir"/bench/bench_sparse --conv --data "$file" --res "$res" --cin 32 --cout 32 --reps 5 \
          --threads "$THREADS" | grep '^sites=')
    torch=$(/usr/bin/python3 bench/torch_conv3d.py --res "$res" --cin 32 --cout 32 --reps 5 --threads "$THREADS" |
            grep '^torch_s=')
    awk -v r="$res" -v a="$sfa" -v b="$torch" 'BEGIN {
      split(a, x, /[ =]/); split(b, y, /[ =]/);  # x: sites occ sparse map dense cpu_sparse cpu_dense at 2..14
      printf "BENCH sparse-conv res=%s c=32->32 sites=%s occupancy=%s sparse_s=%s map_s=%s dense_s=%s torch_s=%s speedup_vs_dense=%.1f speedup_vs_torch=%.1f\n", r, x[2], x[4], x[6], x[8], x[10], y[2], x[10] / x[6], y[2] / x[6];
      printf "# sparse-conv res=%s with one map build per conv: speedup_vs_dense=%.1f speedup_vs_torch=%.1f; cpu: sparse=%s dense=%s torch=%s\n", r, x[10] / (x[6] + x[8]), y[2] / (x[6] + x[8]), x[12], x[14], y[4] }'
  done
  for net in joint aggregation; do
    sfa=$("$bdir"/bench/bench_sparse --train "$net" --data "$dir/sfa_sparse_bench_96.h5" \
          --preset configs/models/paper.yaml --reps 2 --threads "$THREADS" | grep '^dense_s=')
    awk -v n="$net" -v a="$sfa" 'BEGIN { split(a, x, /[ =]/);  # dense sparse cpu_dense cpu_sparse occupied
      printf "BENCH sparse-train-%s res=96 batch=1 dense_s=%s sparse_s=%s speedup_vs_dense=%.1f occupied=%s\n", n, x[2], x[4], x[2] / x[4], x[10];
      printf "# sparse-train-%s cpu: dense=%s sparse=%s\n", n, x[6], x[8] }'
  done
}

# The learned interaction-perception loop (bench/bench_infer.cpp) on a procedural Microwave, cpu-small (shipped weights) and paper
# (random weights) presets: seconds per step against the goal (2 s cpu-small, 10 s paper), mesh time, peak memory
# and the share of each stage.
run_infer() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build}
  cmake --build "$bdir" -j 2 --target bench_infer >/dev/null
  "$bdir"/bench/bench_infer --steps 3 --category Microwave --threads "$THREADS"
}

# Loading and pushing the real PartNet-Mobility objects (../shared/partnet-mobility) against procedural objects of
# the same category in the same run (bench/bench_real_objects.cpp); these were wall-clock assertions in tests.
run_real_objects() {
  local bdir=${SFA_BENCH_BUILD_DIR:-build}
  cmake --build "$bdir" -j 2 --target bench_real_objects >/dev/null
  "$bdir"/bench/bench_real_objects
}

case "${1:-}" in
  gemm) run_gemm ;;
  pt) run_pt ;;
  conv3d) run_conv3d ;;
  train) run_train ;;
  sparse) run_sparse ;;
  observe) run_observe ;;
  datagen) run_datagen ;;
  infer) run_infer ;;
  real_objects) run_real_objects ;;
  all) run_gemm; run_pt; run_conv3d; run_observe; run_datagen; run_train; run_sparse; run_infer ;;
  *) sed -n '2,15p' "$0"; exit 2 ;;
esac

#!/usr/bin/env bash
# The recipe of the shipped weights/ (docs/training.md): datagen of the training episodes (procedural training
# categories) and the validation episodes (procedural unseen categories), the three trainings with the
# configs/train/*-default.yaml configs, export to weights/. Resumable: a finished dataset is kept, an interrupted
# datagen resumes from <out>.partial, a run folder with a checkpoint continues with --resume, a finished run is
# not retrained (its export is redone).
#   scripts/train-default.sh            # data in data/default/, runs in runs/default/, weights in weights/
#   SFA_DEFAULT_DIR=/tmp/d SFA_WEIGHTS=/tmp/w scripts/train-default.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SFA=${SFA:-build/sfa}
DATA=${SFA_DEFAULT_DIR:-data/default}
RUNS=${SFA_DEFAULT_RUNS:-runs/default}
WEIGHTS=${SFA_WEIGHTS:-weights}
TRAIN_EPISODES=${SFA_TRAIN_EPISODES:-400}
VAL_EPISODES=${SFA_VAL_EPISODES:-40}
[ -x "$SFA" ] || { echo "train-default.sh: $SFA not built (scripts/setup.sh)" >&2; exit 1; }
mkdir -p "$DATA" "$RUNS" "$WEIGHTS"

stage() { echo "== $(date -u +%H:%M:%S) $*"; }

datagen() {  # out objects count split seed
  if [ -f "$1" ]; then stage "datagen $1: present"; return; fi
  stage "datagen $1"
  "$SFA" datagen --config configs/datagen/cpu-small.yaml --objects "$2" --count "$3" --split "$4" --seed "$5" \
    --no-progress --out "$1"
}
datagen "$DATA/train.h5" procedural:train "$TRAIN_EPISODES" train 1
datagen "$DATA/val_unseen.h5" procedural:unseen "$VAL_EPISODES" test 2

train() {  # task
  local run="$RUNS/$1" resume=()
  [ -f "$run/checkpoint.h5" ] && resume=(--resume)
  stage "train $1 ${resume[*]}"
  "$SFA" train "$1" --config "configs/train/$1-default.yaml" --data "$DATA/train.h5" --val "$DATA/val_unseen.h5" \
    --out "$run" --export "$WEIGHTS" --quiet "${resume[@]}"
}
train action
train aggregation
train joint
stage "done"
"$SFA" weights check "$WEIGHTS"

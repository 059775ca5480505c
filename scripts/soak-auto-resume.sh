#!/usr/bin/env bash
# Soak test of the exit-time crash of `run --resume DIR` with the default backend (`auto`) on a
# machine without a Vulkan driver (docs/reliability.md, "Exit-time crash"). Not part of
# `cargo test` (it takes minutes). Usage:
#   cargo build --release && scripts/soak-auto-resume.sh [RUNS] [BINARY]
# Prints one line per abnormal exit and a final line `runs=N ok=N abnormal=N`; exits 1 when any
# run exited abnormally.
set -u
runs=${1:-500}
bin=${2:-${CARGO_TARGET_DIR:-target}/release/sloshsph}
case_file="$(dirname "$0")/../cases/ono2007-sloshing.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_RUNTIME_DIR="$work/xdg" VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json
mkdir -p "$XDG_RUNTIME_DIR"
# An interrupted run to resume from: SIGTERM once it has written rows (it checkpoints and stops).
for try in 1 2 3 4 5; do
  rm -rf "$work/base"
  "$bin" run "$case_file" --out "$work/base" --quiet --threads 1 --set time.end=1.0 --set time.settling=0.1 \
    --set output.snapshot_interval=0.25 &
  pid=$!
  while kill -0 $pid 2>/dev/null && ! [ -s "$work/base/timeseries.csv" ]; do sleep 0.01; done
  kill -TERM $pid 2>/dev/null
  wait $pid
  [ -f "$work/base/checkpoint.bin" ] && break
done
[ -f "$work/base/checkpoint.bin" ] || { echo "could not make an interrupted run"; exit 2; }
ok=0; abnormal=0
for i in $(seq 1 "$runs"); do
  rm -rf "$work/r"; cp -a "$work/base" "$work/r"
  "$bin" run --resume "$work/r" --quiet 2>"$work/err"
  rc=$?
  if [ $rc -eq 0 ] && grep -q '"status": "completed"' "$work/r/summary.json"; then
    ok=$((ok + 1))
  else
    abnormal=$((abnormal + 1))
    echo "run $i: exit $rc: $(tail -c 300 "$work/err")"
  fi
done
echo "runs=$runs ok=$ok abnormal=$abnormal"
[ $abnormal -eq 0 ]

#!/usr/bin/env bash
# Soak of the default backend (`auto`) with no Vulkan driver visible (docs/reliability.md,
# "Soak"): RUNS completed runs (every third with its output and error streams into a pipe that
# closes after 100 bytes) and CYCLES run → SIGTERM at a random moment → resume cycles. Any exit
# other than 0 (completed) or 130 (interrupted) is printed and counted. Not part of `cargo test`
# (it takes minutes). Usage:
#   cargo build --release && nice -n 10 scripts/soak.sh [RUNS] [CYCLES] [BINARY]
# Prints `runs=N cycles=N abnormal=N seconds=N` last; exits 1 when any exit was abnormal.
set -u
runs=${1:-300}
cycles=${2:-200}
bin=$(realpath "${3:-${CARGO_TARGET_DIR:-target}/release/sloshsph}")
case_file=$(realpath "$(dirname "$0")/../cases/ono2007-sloshing.toml")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_RUNTIME_DIR="$work/xdg" VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json
mkdir -p "$XDG_RUNTIME_DIR"
tiny=(--set particles.spacing=0.05 --set time.end=1.5 --set time.settling=0.5 --set output.snapshot_interval=0.5)
abnormal=0
bad() { abnormal=$((abnormal + 1)); echo "$1: exit $2: $(tail -c 300 "$work/err" 2>/dev/null)"; }
start=$(date +%s)
done_runs=0
for i in $(seq 1 "$runs"); do
  rm -rf "$work/r"
  if [ $((i % 3)) -eq 0 ]; then
    "$bin" run "$case_file" --out "$work/r" --threads 1 "${tiny[@]}" 2>&1 | head -c 100 >/dev/null
    rc=${PIPESTATUS[0]}; : >"$work/err"
  else
    "$bin" run "$case_file" --out "$work/r" --threads 1 "${tiny[@]}" >/dev/null 2>"$work/err"
    rc=$?
  fi
  if [ "$rc" -ne 0 ] || ! grep -q '"status": "completed"' "$work/r/summary.json" 2>/dev/null; then
    bad "run $i" "$rc"
  else
    done_runs=$((done_runs + 1))
  fi
done
done_cycles=0; tries=0
while [ "$done_cycles" -lt "$cycles" ] && [ "$tries" -lt $((cycles * 3)) ]; do
  tries=$((tries + 1))
  rm -rf "$work/c"
  "$bin" run "$case_file" --out "$work/c" --quiet --threads 1 "${tiny[@]}" 2>"$work/err" &
  pid=$!
  while kill -0 $pid 2>/dev/null && ! [ -s "$work/c/timeseries.csv" ]; do sleep 0.005; done
  sleep "0.$((RANDOM % 300))"
  kill -TERM $pid 2>/dev/null
  wait $pid; rc=$?
  case $rc in
    0) continue ;;                     # it completed before the signal: not a cycle
    130) ;;
    *) bad "cycle $tries (run)" "$rc"; continue ;;
  esac
  "$bin" run --resume "$work/c" --quiet 2>"$work/err"
  rc=$?
  if [ "$rc" -ne 0 ] || ! grep -q '"status": "completed"' "$work/c/summary.json"; then
    bad "cycle $tries (resume)" "$rc"
  else
    done_cycles=$((done_cycles + 1))
  fi
done
echo "runs=$done_runs cycles=$done_cycles abnormal=$abnormal seconds=$(( $(date +%s) - start ))"
[ "$abnormal" -eq 0 ]

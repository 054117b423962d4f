#!/usr/bin/env bash
# How well `tray render` uses the cores: renders each scene of scenes/ (or those given) with one
# thread and with THREADS, twice each, and prints the rays per second of the better run of
# each and the parallel efficiency, Mrays/s(THREADS) / (THREADS x Mrays/s(1)). On an idle
# machine every scene should be near 1; a scene far below it points at threads contending for
# something, such as a cache line that one writes and another reads (docs/performance.md).
#   bench/thread-scaling.sh TRAY [THREADS=2] [SPP=8] [SCENE...]
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 TRAY [THREADS] [SPP] [SCENE...]" >&2
  exit 2
fi
tray=$(realpath "$1")
threads=${2:-2} spp=${3:-8}
shift $(( $# < 3 ? $# : 3 ))
root=$(cd "$(dirname "$0")/.." && pwd)
scenes=("$@")
if [[ ${#scenes[@]} -eq 0 ]]; then
  for s in "$root"/scenes/*.json "$root"/scenes/*.pbrt; do scenes+=("$s"); done
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mrays() {  # scene threads: the better of two runs
  local best=0 m
  for _ in 1 2; do
    m=$("$tray" render "$1" --spp "$spp" --threads "$2" -o "$out/image.exr" 2>&1 | grep -o '[0-9.]* Mrays/s' | cut -d' ' -f1)
    best=$(awk -v a="$best" -v b="$m" 'BEGIN { print (b > a) ? b : a }')
  done
  echo "$best"
}
printf '%-28s %10s %10s %10s\n' scene "1 thread" "$threads threads" efficiency
for s in "${scenes[@]}"; do
  one=$(mrays "$s" 1)
  many=$(mrays "$s" "$threads")
  printf '%-28s %10s %10s %10s\n' "$(basename "$s")" "$one" "$many" "$(awk -v a="$one" -v b="$many" -v n="$threads" 'BEGIN { printf "%.2f", b / (n * a) }')"
done

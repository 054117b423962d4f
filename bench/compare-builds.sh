#!/usr/bin/env bash
# Compares two builds of tray-bench-render side by side: runs A, then B, ROUNDS times, and
# prints each one's median time and the median of the per-round ratios B/A. Adjacent runs share
# the machine's state, so the ratios hold where single timings drift (docs/performance.md).
#   bench/compare-builds.sh A_BENCH B_BENCH [ROUNDS=12] [SPP=8]
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 A_BENCH B_BENCH [ROUNDS] [SPP]" >&2
  exit 2
fi
rounds=${3:-12} spp=${4:-8}
# Both binaries run from fresh copies, new ones every round: on this project's machine the same
# bytes rendered up to 5 % faster or slower from one copy of the file to another (where the page
# cache put its code), so one copy of each would carry a lasting bias into every round's ratio.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seconds() { "$1" --spp "$spp" --threads 2 --runs 1 | grep -o '"median_seconds":[0-9.]*' | cut -d: -f2; }
ta=() tb=() ratios=()
for ((i = 0; i < rounds; ++i)); do
  rm -f "$tmp"/a* "$tmp"/b*
  a=$tmp/a$i b=$tmp/b$i
  cp "$1" "$a"
  cp "$2" "$b"
  x=$(seconds "$a")
  y=$(seconds "$b")
  ta+=("$x") tb+=("$y") ratios+=("$(awk -v x="$x" -v y="$y" 'BEGIN { printf "%.4f", y / x }')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "A: median $(median "${ta[@]}") s; B: median $(median "${tb[@]}") s; B/A: median $(median "${ratios[@]}") of ${ratios[*]}"

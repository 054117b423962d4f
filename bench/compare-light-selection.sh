#!/usr/bin/env bash
# Noise against time of the light selections on scenes of scenes/: for each scene, a reference
# at REF_SPP with "power", then each selection at SPP, timed (CPU seconds of one thread, less
# sensitive to other load than wall time) and compared with the reference (tray compare's
# relMSE). Efficiency is 1 / (relMSE x time). Renders at half the scene's resolution.
#   bench/compare-light-selection.sh [SPP=32] [REF_SPP=1024] [SCENE...]
set -euo pipefail
cd "$(dirname "$0")/.."
tray=build/app/tray
[ -x "$tray" ] || { echo "build tray first (scripts/setup)" >&2; exit 1; }
spp=${1:-32}
ref_spp=${2:-1024}
shift $(( $# > 2 ? 2 : $# ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(many-lights dof-spheres phong-bunny sphere-point-infinite cutout-lattice cornell-glossy)
work=$(mktemp -d)
trap 'rm -rf "$work"; rm -f scenes/.light-selection-*.json' EXIT
printf '%-22s %-6s %10s %12s %12s\n' scene mode cpu_s relmse efficiency
for name in "${scenes[@]}"; do
  for mode in power bvh; do
    # A copy beside the original, so that its relative paths still hold.
    python3 - "scenes/$name.json" "scenes/.light-selection-$name-$mode.json" "$mode" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
w, h = s["render"]["resolution"]
s["render"]["resolution"] = [max(1, w // 2), max(1, h // 2)]
s["render"]["light_selection"] = sys.argv[3]
json.dump(s, open(sys.argv[2], "w"))
PY
  done
  "$tray" render "scenes/.light-selection-$name-power.json" --spp "$ref_spp" -q -o "$work/ref.exr" >/dev/null 2>&1
  for mode in power bvh; do
    /usr/bin/time -f '%U' -o "$work/time" "$tray" render "scenes/.light-selection-$name-$mode.json" --spp "$spp" --threads 1 \
      -q -o "$work/$mode.exr" >/dev/null 2>&1
    cpu=$(tail -1 "$work/time")
    rel=$("$tray" compare "$work/$mode.exr" "$work/ref.exr" | awk '/^relmse/ {print $2}')
    eff=$(python3 -c "print(f'{1 / (float(\"$rel\") * max(float(\"$cpu\"), 1e-3)):.1f}')")
    printf '%-22s %-6s %10s %12s %12s\n' "$name" "$mode" "$cpu" "$rel" "$eff"
  done
done

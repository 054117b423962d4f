#!/usr/bin/env bash
# How long tray takes to read large scenes and build their accelerators: a generated pbrt-v4
# scene of 1.44 M triangles written inline (46 MB of text), and, when ../shared is there, the
# Stanford dragon as a compressed PLY (871,414 triangles) in a JSON scene. Each is rendered at
# 8x8 pixels and 1 sample, so that the time is the loading; with a second binary the two take
# turns ROUNDS times. Prints each run's wall time and the medians (docs/performance.md).
#   bench/load.sh TRAY [OTHER_TRAY] [ROUNDS=3]
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 TRAY [OTHER_TRAY] [ROUNDS]" >&2
  exit 2
fi
trays=("$(realpath "$1")")
[[ $# -ge 2 && -n $2 ]] && trays+=("$(realpath "$2")")
rounds=${3:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# Eight height fields of 300 x 300 quads, each its own trianglemesh.
awk 'BEGIN {
  n = 300
  print "LookAt 0 3 4  0 0 0  0 1 0"
  print "Camera \"perspective\" \"float fov\" 45"
  print "Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 8"
  print "WorldBegin"
  print "LightSource \"infinite\" \"rgb L\" [1 1 1]"
  for (k = 0; k < 8; ++k) {
    printf "AttributeBegin\nTranslate 0 %g 0\nShape \"trianglemesh\" \"point3 P\" [\n", k * 0.3
    for (i = 0; i <= n; ++i)
      for (j = 0; j <= n; ++j) {
        x = i / n * 2 - 1; z = j / n * 2 - 1
        printf "%.6f %.6f %.6f\n", x, 0.1 * sin(7 * x) * cos(5 * z) + 0.01 * ((i * 7 + j * 13) % 17) / 17, z
      }
    print "] \"integer indices\" ["
    for (i = 0; i < n; ++i)
      for (j = 0; j < n; ++j) {
        a = i * (n + 1) + j; c = a + n + 1
        printf "%d %d %d %d %d %d\n", a, c, a + 1, a + 1, c, c + 1
      }
    print "]\nAttributeEnd"
  }
}' > "$dir/heightfields.pbrt"
scenes=("$dir/heightfields.pbrt")

dragon=$(realpath "$(dirname "$0")/../..")/shared/scenes/meshes/dragon_vrip.ply.gz
if [[ -f $dragon ]]; then
  cat > "$dir/dragon.json" <<EOF
{"render": {"resolution": [8, 8], "spp": 1},
 "camera": {"fov": 35, "look_at": {"eye": [0, 1.4, 3.2], "target": [0, 1.2, 0]}},
 "materials": [{"name": "d", "type": "lambertian", "albedo": 0.6}],
 "shapes": [{"type": "mesh", "file": "$dragon", "material": "d", "transform": [{"scale": 10}]}],
 "lights": [{"type": "infinite", "radiance": 1}]}
EOF
  scenes+=("$dir/dragon.json")
else
  echo "the dragon skipped: $dragon is not there" >&2
fi

median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
for scene in "${scenes[@]}"; do
  declare -A times=()
  for ((r = 0; r < rounds; ++r)); do
    for t in "${trays[@]}"; do
      start=$(date +%s.%N)
      "$t" render "$scene" --spp 1 --resolution 8x8 --quiet -o "$dir/out.exr" 2>/dev/null
      s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
      times[$t]+="$s "
    done
  done
  for t in "${trays[@]}"; do
    # shellcheck disable=SC2086
    echo "$(basename "$scene"): $t: ${times[$t]}s; median $(median ${times[$t]}) s"
  done
  unset times
done

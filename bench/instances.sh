#!/usr/bin/env bash
# A field of N x N copies of the Stanford bunny written as one pbrt-v4 scene with object
# instancing, loaded and rendered by tray: prints the load-and-build time, the render time and
# the peak memory (docs/performance.md). Needs ../shared/scenes/meshes/bunny.ply.
#   bench/instances.sh TRAY [N=40] [SPP=4]
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 TRAY [N] [SPP]" >&2
  exit 2
fi
tray=$(realpath "$1") n=${2:-40} spp=${3:-4}
bunny=$(realpath "$(dirname "$0")/../..")/shared/scenes/meshes/bunny.ply
if [[ ! -f $bunny ]]; then
  echo "skipped: $bunny is not there" >&2
  exit 0
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
{
  echo 'LookAt 0 -1.6 1.1  0 0 0  0 0 1'
  echo 'Camera "perspective" "float fov" 50'
  echo 'Film "rgb" "integer xresolution" 256 "integer yresolution" 256'
  echo 'WorldBegin'
  echo 'LightSource "infinite" "rgb L" [1 1 1]'
  echo 'Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]'
  echo 'Shape "trianglemesh" "point3 P" [-5 -5 -0.02 5 -5 -0.02 5 5 -0.02 -5 5 -0.02] "integer indices" [0 1 2 0 2 3]'
  echo 'ObjectBegin "bunny"'
  echo '  Rotate 90 1 0 0'
  echo "  Shape \"plymesh\" \"string filename\" \"$bunny\""
  echo 'ObjectEnd'
  awk -v n="$n" 'BEGIN {
    for (i = 0; i < n; ++i)
      for (j = 0; j < n; ++j)
        printf "AttributeBegin\n  Translate %g %g 0\n  Rotate %d 0 0 1\n  Scale 0.5 0.5 0.5\n  ObjectInstance \"bunny\"\nAttributeEnd\n",
               (i - (n - 1) / 2) * 0.12, (j - (n - 1) / 2) * 0.12, (i * 37 + j * 61) % 360
  }'
} > "$dir/bunnies.pbrt"
/usr/bin/time -f '%e s, %M KiB peak' "$tray" render "$dir/bunnies.pbrt" --spp "$spp" -o "${OUT:-$dir/bunnies.exr}" 2>&1 | grep -v warning

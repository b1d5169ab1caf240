#!/usr/bin/env bash
# Goal 1 of the drop-off warning over walks, not only over seeds (docs/hazards.md, "Goal 1"):
# the four library scenes with a drop of 0.15 m or more, each approached along 16 walks
# the library does not hold, written as scene files into OUT (default walks/) and scored with
# `vwc eval` into OUT/report:
#   - 8 at 0.8 m/s: holding height 0.9 or 1.3 m (the thesis's 0.8-1.3 m band, §3.1), tilt 30 or
#     45 deg, starting 0.5 m to the left or right of the library walk's line (an angled approach);
#   - 8 at 1.2 m/s with stronger bob and sway: height 1.0 or 1.2 m, tilt 33 or 40 deg, starting
#     0.3 m to the left or right and 0.5 m farther back.
# The scene's objects are the library's (everything before its `trajectory:`); only the walk is
# new. Usage: scripts/hazard_walks.sh [OUT] (after a build: build/vwc).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-walks}"
mkdir -p "$out"
# scene, start x y, end x y of the library walk
walks=(
  "platform_edge 0 -1 0 2.8"
  "corridor_hole 0 0 0 3.0"
  "stairs_down 0 0 0 3.5"
  "stairs_down_side 0.3 -0.5 0.3 3.3"
)
# one scene file: the library scene's objects, a new name and duration, a straight path
write_walk() {  # scene tag x0 y0 x1 y1 speed height tilt bob sway duration
  local scene=$1 tag=$2 x0=$3 y0=$4 x1=$5 y1=$6 speed=$7 height=$8 tilt=$9 bob=${10} sway=${11}
  local duration=${12} file="$out/${1}_$2.yaml"
  awk -v name="${scene}_${tag}" -v duration="$duration" '
    /^trajectory:/ { exit }
    /^name:/ { print "name: " name; next }
    /^duration_s:/ { print "duration_s: " duration; next }
    { print }' "scenes/library/$scene.yaml" > "$file"
  cat >> "$file" <<EOF
trajectory:
  path: {points_m: [[$x0, $y0], [$x1, $y1]], speed_m_s: $speed, start_s: 1, height_m: $height, tilt_deg: $tilt}
  walking: {bob_amplitude_m: $bob, sway_amplitude_m: $sway}
EOF
}
for walk in "${walks[@]}"; do
  read -r scene x0 y0 x1 y1 <<< "$walk"
  for side in -1 1; do
    for height in 0.9 1.3; do
      for tilt in 30 45; do
        x=$(awk -v x="$x0" -v s="$side" 'BEGIN { print x + 0.5 * s }')
        write_walk "$scene" "h${height}_t${tilt}_x${side}" "$x" "$y0" "$x1" "$y1" 0.8 "$height" \
          "$tilt" 0.015 0.01 10
      done
    done
    for height in 1.0 1.2; do
      for tilt in 33 40; do
        x=$(awk -v x="$x0" -v s="$side" 'BEGIN { print x + 0.3 * s }')
        y=$(awk -v y="$y0" 'BEGIN { print y - 0.5 }')
        write_walk "$scene" "fast_h${height}_t${tilt}_x${side}" "$x" "$y" "$x1" "$y1" 1.2 \
          "$height" "$tilt" 0.02 0.015 8
      done
    done
  done
done
build/vwc eval "$out"/*.yaml --report "$out/report"

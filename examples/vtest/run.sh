#!/bin/bash
# Reruns the vtest example (examples/vtest/README.md): calibration, fit, track, scores, the blob
# width, report and checks. Usage: examples/vtest/run.sh SKISKILL BLOB_WIDTH OUT
#   SKISKILL    the skiskill program (build/skiskill)
#   BLOB_WIDTH  the blob_width program (build/examples/vtest/blob_width, or g++ blob_width.cc)
#   OUT         a scratch folder (replaced)
# Exit status: 0 when every check of issue #13 passes, 1 when one fails or a step fails.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
skiskill="$1"; blob_width="$2"; out="$3"
clip="${VTEST_CLIP:-/usr/share/doc/opencv-doc/examples/data/vtest.avi}"
first=625 count=100
if [ ! -r "$clip" ]; then
  echo "run.sh: $clip: not found (Debian's opencv-doc has it: bash tools/install_deps.sh)" >&2
  exit 1
fi
rm -rf "$out"; mkdir -p "$out"

# 1. The camera (README: from the pedestrians' heights and the verticals, camera 6.64 m high).
"$skiskill" camera --out "$out/camera.json" --size 768x576 --fps 10 --focal-px 1500 \
  --position 0,0,6.64 --look-at 10,0,4.259
cmp "$out/camera.json" "$here/camera.json"  # the committed calibration is this one

# 2. The first pose: the rough start read off frame 625 (README), refined against its silhouette.
"$skiskill" fit "$clip" --camera "$here/camera.json" --body "$here/walker.yaml" --frame $first \
  --rough 15.19,-0.02,27 --stance upright --shadow-ratio 0.7 --out "$out/fit"
cmp "$out/fit/init.csv" "$here/init.csv"

# 3. The track: 100 frames from 625, the silhouette weighted 4x, no first-frame appearance
# anchor, limbs left off the silhouette searched each frame; overlays every 10 frames.
"$skiskill" track "$clip" --camera "$here/camera.json" --body "$here/walker.yaml" \
  --init "$here/init.csv" --first-frame $first --frame-count $count --shadow-ratio 0.7 \
  --region-weight 4 --anchor-weight 0 --limb-search --overlay-every 10 --quiet \
  --out "$out/track" || echo "skiskill track failed (exit $?): the checks say what"

# 4. Scores: check.py runs skiskill evaluate with the step period it finds in the track.

# 5. The independent estimate: the foreground blob's width, tracker-free.
"$blob_width" "$clip" $first $count 385 482 > "$out/blob_width.csv"

# 6. Report and checks.
/usr/bin/python3 "$here/check.py" "$out" "$skiskill"

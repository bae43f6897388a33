#!/usr/bin/env bash
# Fills a corpus folder for one fuzz target with its seeds: the project's own files of that kind
# (scenarios/, results/, tests/, body/model/) and the hand-written seeds under fuzz/seeds/<target>/.
# Usage: bash fuzz/seed_corpus.sh <target> <folder>
set -euo pipefail
target=$1
out=$2
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
n=0
add() {  # add <file> [head lines]
  local name
  name="$(echo "${1#"$root"/}" | tr '/' '_')"
  if [ $# -gt 1 ]; then head -n "$2" "$1" >"$out/$name"; else cp "$1" "$out/$name"; fi
  n=$((n + 1))
}
ladders() { grep -rl expected_order "$root/scenarios" --include='*.yaml' | sort; }
case "$target" in
  scenario)
    while read -r f; do grep -q expected_order "$f" || add "$f"; done \
      < <(find "$root/scenarios" -name '*.yaml' | sort) ;;
  ladder) while read -r f; do add "$f"; done < <(ladders) ;;
  sweep)
    add "$root/tests/small_sweep.yaml"
    for f in "$root"/results/sensitivity/*.yaml; do add "$f"; done ;;
  body_model) add "$root/body/model/skier.yaml" ;;
  trajectory_csv)
    # The first rows of each kind of CSV the pipeline writes (whole files only make runs slower).
    for f in "$root"/results/paper/skiers/beginner/*.csv "$root"/results/paper/skiers/expert_a/track.csv; do
      add "$f" 6
    done ;;
  trajectory_roundtrip | camera_json | cell_json) ;;
  *) echo "seed_corpus.sh: unknown target '$target'" >&2; exit 2 ;;
esac
if [ -d "$root/fuzz/seeds/$target" ]; then
  for f in "$root/fuzz/seeds/$target"/*; do [ -f "$f" ] && add "$f"; done
fi
echo "seed_corpus.sh: $n seeds for $target in $out"

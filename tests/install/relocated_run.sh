#!/usr/bin/env bash
# The installed program runs from anywhere, with no way back to the source tree: installs the
# build to a temporary prefix, checks that the installed binary holds no path of the source or
# build tree, moves the prefix elsewhere, and runs `skiskill run` on the installed pair ladder
# from the moved copy (SKISKILL_DATA_DIR unset, working folder elsewhere). Then, with the moved
# copy's data removed, `run` must exit 2 naming what it looked for (no fallback to the source).
# Usage: relocated_run.sh BUILD_DIR SOURCE_DIR
source "$(dirname "$0")/install_to_temp.sh" relocated "$1" "$2"
for path in "$source" "$build"; do
  if strings "$work/prefix/bin/skiskill" | grep -F "$path"; then
    echo "relocated_run: the installed skiskill holds the path $path"; exit 1
  fi
done
mv "$work/prefix" "$work/moved"
mkdir "$work/cwd" && cd "$work/cwd"
unset SKISKILL_DATA_DIR
ladder="$work/moved/share/skiskill/scenarios/knobs/pairs/smoothness.yaml"
"$work/moved/bin/skiskill" run "$ladder" --out "$work/out" --no-figures --quiet --jobs 2
test -f "$work/out/report.json"
grep -q '"agrees_with_expected_order": true' "$work/out/report.json" || { echo "relocated_run: ranking disagrees"; exit 1; }
echo "relocated_run: the moved install ran the pair ladder and ranked it as expected"

mv "$work/moved/share" "$work/share-away"
rc=0
"$work/moved/bin/skiskill" run --out "$work/out2" --quiet 2> "$work/stderr" || rc=$?
cat "$work/stderr"
[ "$rc" -eq 2 ] || { echo "relocated_run: without its data, run exited $rc, not 2"; exit 1; }
grep -q "SKISKILL_DATA_DIR" "$work/stderr"
[ ! -e "$work/out2" ] || { echo "relocated_run: partial output without data"; exit 1; }
echo "relocated_run: without its data the moved install exits 2 and names SKISKILL_DATA_DIR"

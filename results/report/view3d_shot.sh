#!/usr/bin/env bash
# A headless-Chromium screenshot of one room's interactive 3D view in a
# `thermo report` page: a page beside PAGE with the head, that room's
# <figure class="view3d"> and the viewer script, opened as #pick-test so the
# room's first detected window is clicked and its posteriors are shown
# (WebGL on SwiftShader). Called by regenerate.sh.
# Usage: results/report/view3d_shot.sh PAGE ROOM OUT.png
set -euo pipefail
page=$1 room=$2 out=$3
id=${room//[^a-zA-Z0-9]/_}
view_page=$(dirname "$page")/view3d_only.html
{
  sed -n '1,/<\/head><body>/p' "$page"
  sed -n "/<figure class=\"view3d wide\" id=\"view3d-$id\"/,/<\/figure>/p" "$page"
  sed -n '/<!-- view3d-script begin/,/<!-- view3d-script end -->/p' "$page"
  echo '</body></html>'
} >"$view_page"
grep -q "id=\"view3d-$id\"" "$view_page" || { echo "view3d_shot.sh: $page has no 3D view of $room" >&2; exit 1; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
chromium --headless=new --use-angle=swiftshader --enable-unsafe-swiftshader --no-sandbox \
  --no-first-run --user-data-dir="$profile" --hide-scrollbars --window-size=1000,760 \
  --virtual-time-budget=10000 --screenshot="$out" "file://$view_page#pick-test" >/dev/null 2>&1
[[ -s "$out" ]] || { echo "view3d_shot.sh: chromium wrote no $out" >&2; exit 1; }
echo "view3d_shot.sh: $out ($(stat -c %s "$out") bytes)"

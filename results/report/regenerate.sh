#!/usr/bin/env bash
# Regenerates results/report/: `thermo report` over a regression-suite output
# folder (default renders: the 8 worst rooms by windows f1 / label accuracy and
# the 2 best), two half-scale headless-Chromium screenshots of the page (its
# top, and its renders section), the three renders of two rooms, and a
# screenshot of the first of them's interactive 3D view with its first
# detected window clicked (screenshot_view3d.png, view3d_shot.sh). Needs
# chromium (tools/setup.sh installs it).
# Usage: results/report/regenerate.sh THERMO_EXE SUITE_OUT_DIR [ROOM ...]
#   e.g. results/report/regenerate.sh build/scenarios/thermo out/report-reg
# after `thermo suite scenarios/suites/regression.yaml --out out/report-reg --threads 2`.
set -euo pipefail
thermo=$1 dir=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
"$thermo" report "$dir" --no-progress
page=$(cd "$dir" && pwd)/index.html
bash "$here/../../tests/scenarios/check_report_page.sh" "$page"
shot() {  # shot FILE URL HEIGHT
  local profile
  profile=$(mktemp -d)
  chromium --headless=new --use-angle=swiftshader --enable-unsafe-swiftshader --no-sandbox \
    --no-first-run --user-data-dir="$profile" \
    --hide-scrollbars --force-device-scale-factor=0.5 --window-size=1280,"$3" \
    --virtual-time-budget=10000 --screenshot="$1" "$2" >/dev/null 2>&1
  rm -rf "$profile"
}
shot "$here/screenshot_top.png" "file://$page" 1800
# The renders section alone (a headless screenshot starts at the top of the
# page): the page's head plus everything from <h2 id="renders">, beside
# index.html so that the relative image paths resolve.
renders_page=$(dirname "$page")/renders_only.html
{ sed -n '1,/<\/head><body>/p' "$page"; sed -n '/<h2 id="renders">/,$p' "$page"; } >"$renders_page"
shot "$here/screenshot_renders.png" "file://$renders_page" 2600
# Renders of the given rooms, else of the worst and of the best rendered room.
rooms=("$@")
if [[ ${#rooms[@]} -eq 0 ]]; then
  mapfile -t rendered < <(grep -o 'section id="room-[^"]*"' "$page" | sed 's/section id="room-//; s/"$//')
  rooms=("${rendered[0]}" "${rendered[${#rendered[@]}-2]}")  # auto: 8 worst, then 2 best
fi
rm -f "$here"/*_view.png "$here"/*_plan.png "$here"/*_hist.png
for room in "${rooms[@]}"; do
  cp "$dir/report/${room}_view.png" "$dir/report/${room}_plan.png" "$dir/report/${room}_hist.png" "$here/"
done
bash "$here/view3d_shot.sh" "$page" "${rooms[0]}" "$here/screenshot_view3d.png"
echo "results/report regenerated from $dir (rooms: ${rooms[*]})"

#!/usr/bin/env bash
# ctest `report_chromium`: a one-room suite, `thermo report` with its renders,
# then the page in headless Chromium must load with every image and no console
# message, and its interactive 3D view must draw (check_report_page.sh); and the
# checker must reject a copy of the page with one image path broken, a copy
# that logs a console error and a copy without the embedded three.js viewer
# script (as if the library were missing), so the test can fail; and the page
# of a two-cell sweep folder must load cleanly with its curves. Skipped
# (exit 77) when Chromium is not installed.
# Usage: report_chromium_test.sh THERMO_EXE SOURCE_DIR WORK_DIR
set -u
thermo=$1 source_dir=$2 work=$3
check="$source_dir/tests/scenarios/check_report_page.sh"
if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then
  echo "chromium is not installed (apt-get install chromium): skipped"
  exit 77
fi
fail() {
  echo "report_chromium_test: $*" >&2
  exit 1
}
rm -rf "$work"
mkdir -p "$work"
"$thermo" suite "$source_dir/tests/scenarios/suites/report.yaml" --out "$work/suite" \
  --threads 2 --no-progress >"$work/suite.log" 2>&1 || fail "thermo suite failed: $(tail -n 5 "$work/suite.log")"
"$thermo" report "$work/suite" --no-progress >"$work/report.log" 2>&1 ||
  fail "thermo report failed: $(tail -n 5 "$work/report.log")"
page="$work/suite/index.html"
grep -q 'src="report/smoke_two_windows_view.png"' "$page" || fail "$page has no render of the room"
grep -q '<figure class="view3d' "$page" || fail "$page has no 3D view of the room"
bash "$check" "$page" || fail "the report page does not load cleanly (see above)"

# The checker must catch a missing image ...
sed 's#src="report/smoke_two_windows_plan.png"#src="report/no_such_file.png"#' "$page" \
  >"$work/suite/broken_image.html"
grep -q 'no_such_file.png' "$work/suite/broken_image.html" || fail "could not break an image path"
bash "$check" "$work/suite/broken_image.html"
[[ $? -eq 1 ]] || fail "the checker accepted a page with a missing image"
# ... and a console error.
sed 's#</body>#<script>console.error("deliberate")</script></body>#' "$page" \
  >"$work/suite/broken_console.html"
bash "$check" "$work/suite/broken_console.html"
[[ $? -eq 1 ]] || fail "the checker accepted a page that logs a console error"
# ... and a page without the three.js viewer script.
sed '/<!-- view3d-script begin/,/<!-- view3d-script end -->/d' "$page" >"$work/suite/broken_view3d.html"
grep -q 'id="view3d-script"' "$work/suite/broken_view3d.html" && fail "could not strip the viewer script"
bash "$check" "$work/suite/broken_view3d.html"
[[ $? -eq 1 ]] || fail "the checker accepted a page without the 3D viewer script"

# A sweep folder's page (two cells of one coarse room): the curves load, the
# crossing table and the worst cells with their commands are there.
"$thermo" sweep "$source_dir/tests/accuracy/suites/sweep_tiny.yaml" --out "$work/sweep" \
  --threads 2 --no-progress >"$work/sweep.log" 2>&1 || fail "thermo sweep failed: $(tail -n 5 "$work/sweep.log")"
"$thermo" report "$work/sweep" >"$work/sweep_report.log" 2>&1 ||
  fail "thermo report on the sweep failed: $(tail -n 5 "$work/sweep_report.log")"
sweep_page="$work/sweep/index.html"
grep -q 'src="plots/windows_f1.png"' "$sweep_page" || fail "$sweep_page has no windows_f1 curve"
grep -q '<h2>Worst cells</h2>' "$sweep_page" || fail "$sweep_page has no worst cells"
grep -q "thermo suite $work/sweep/cells/tiny_c0[01]/suite.yaml" "$sweep_page" ||
  fail "$sweep_page has no rerun command for a cell"
bash "$check" "$sweep_page" || fail "the sweep page does not load cleanly (see above)"
echo "report_chromium_test: the suite and sweep reports load cleanly; all three broken copies were rejected"

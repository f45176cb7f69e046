#!/usr/bin/env bash
# Opens a report page (index.html of `thermo report`) in headless Chromium with
# no network and checks that it loads cleanly: no console message at all
# (Chromium 156 prints every console.* call and every uncaught error on stderr
# as an ":INFO:CONSOLE:" line under --enable-logging=stderr), and every <img>
# loaded (the page's own load handler writes the counts into the body's
# data-images / data-images-failed attributes, read back with --dump-dom); and,
# when the page has interactive 3D views (<figure class="view3d">), that the
# viewer script ran over every one (body data-views / data-views-drawn), that
# each view's WebGL canvas drew at least MIN_DRAWN_PIXELS (default 2000)
# pixels other than the background (its data-drawn-pixels, read back from the
# drawing buffer by the page), that a click on each view's first detected
# window shows its posteriors (the page opened as PAGE#pick-test clicks them
# itself: body data-picks / data-picks-shown), and that report/three.LICENSE
# is beside the page.
# WebGL runs on SwiftShader (software; --use-angle=swiftshader
# --enable-unsafe-swiftshader, which opts in without a console warning).
# Usage: check_report_page.sh PAGE.html
# Exit: 0 clean, 1 not clean (the reason on stderr), 77 Chromium not installed
# (ctest SKIP_RETURN_CODE), 2 usage.
set -u
page=${1:-}
if [[ -z "$page" || ! -f "$page" ]]; then
  echo "check_report_page.sh: give an existing HTML file (got '${page}')" >&2
  exit 2
fi
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "check_report_page.sh: chromium is not installed (apt-get install chromium); skipped" >&2
  exit 77
fi
page=$(cd "$(dirname "$page")" && pwd)/$(basename "$page")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# --no-proxy-server and a blackhole host resolver: the page must need no network.
timeout 90 "$browser" --headless=new --use-angle=swiftshader --enable-unsafe-swiftshader \
  --no-sandbox --no-first-run \
  --user-data-dir="$work/profile" --no-proxy-server \
  --host-resolver-rules="MAP * ~NOTFOUND" --enable-logging=stderr --v=0 \
  --virtual-time-budget=10000 --dump-dom "file://$page#pick-test" >"$work/dom.html" 2>"$work/log.txt"
status=$?
if [[ $status -ne 0 ]]; then
  echo "check_report_page.sh: chromium exited with $status on $page; its log:" >&2
  tail -n 20 "$work/log.txt" >&2
  exit 1
fi
body=$(grep -o '<body[^>]*>' "$work/dom.html" | head -n 1)
images=$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<<"$body")
failed=$(sed -n 's/.*data-images-failed="\([0-9]*\)".*/\1/p' <<<"$body")
expected=$(grep -o '<img ' "$page" | wc -l)
result=0
if [[ -z "$images" || -z "$failed" ]]; then
  echo "check_report_page.sh: $page: the load handler did not run (no data-images on <body>: $body)" >&2
  result=1
elif [[ "$failed" != 0 ]]; then
  echo "check_report_page.sh: $page: $failed of $images images failed to load" >&2
  result=1
elif [[ "$images" != "$expected" ]]; then
  echo "check_report_page.sh: $page: the browser saw $images images, the file has $expected <img> tags" >&2
  result=1
fi
views_expected=$(grep -o '<figure class="view3d' "$page" | wc -l)
if [[ "$views_expected" -gt 0 ]]; then
  views=$(sed -n 's/.*data-views="\([0-9]*\)".*/\1/p' <<<"$body")
  drawn=$(sed -n 's/.*data-views-drawn="\([0-9]*\)".*/\1/p' <<<"$body")
  if [[ -z "$views" || -z "$drawn" ]]; then
    echo "check_report_page.sh: $page: the 3D viewer script did not run (no data-views on <body>: $body)" >&2
    result=1
  elif [[ "$views" != "$views_expected" || "$drawn" != "$views_expected" ]]; then
    echo "check_report_page.sh: $page: $drawn of $views 3D views drew (the file has $views_expected)" >&2
    result=1
  fi
  picks=$(sed -n 's/.*data-picks="\([0-9]*\)".*/\1/p' <<<"$body")
  shown=$(sed -n 's/.*data-picks-shown="\([0-9]*\)".*/\1/p' <<<"$body")
  if [[ -n "$views" && ( -z "$picks" || "$picks" != "$shown" ) ]]; then
    echo "check_report_page.sh: $page: a click on a detected window showed its posteriors in ${shown:-?} of ${picks:-?} views" >&2
    result=1
  fi
  min=${MIN_DRAWN_PIXELS:-2000}
  while read -r count; do
    if [[ "$count" -lt "$min" ]]; then
      echo "check_report_page.sh: $page: a 3D view drew $count non-background pixels (< $min)" >&2
      result=1
    fi
  done < <(grep -o 'data-drawn-pixels="[0-9]*"' "$work/dom.html" | grep -o '[0-9]*')
  drawn_pixels=$(grep -o 'data-drawn-pixels="[0-9]*"' "$work/dom.html" | grep -o '[0-9]*' | tr '\n' ' ')
  if [[ ! -s "$(dirname "$page")/report/three.LICENSE" ]]; then
    echo "check_report_page.sh: $page: report/three.LICENSE is missing" >&2
    result=1
  fi
fi
if grep -q ':CONSOLE' "$work/log.txt"; then
  echo "check_report_page.sh: $page: console messages:" >&2
  grep ':CONSOLE' "$work/log.txt" >&2
  result=1
fi
if [[ $result -eq 0 ]]; then
  echo "check_report_page.sh: $page: $images images loaded, $views_expected 3D views drew" \
    "(non-background pixels: ${drawn_pixels:-none}; window clicks shown: ${shown:-0}/${picks:-0})," \
    "no console messages"
fi
exit $result

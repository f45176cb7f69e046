#!/usr/bin/env bash
# Opens a report page (index.html of `thermo report`) in headless Chromium with
# no network and checks that it loads cleanly: no console message at all
# (Chromium 156 prints every console.* call and every uncaught error on stderr
# as an ":INFO:CONSOLE:" line under --enable-logging=stderr), and every <img>
# loaded (the page's own load handler writes the counts into the body's
# data-images / data-images-failed attributes, read back with --dump-dom).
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
timeout 90 "$browser" --headless=new --disable-gpu --no-sandbox --no-first-run \
  --user-data-dir="$work/profile" --no-proxy-server \
  --host-resolver-rules="MAP * ~NOTFOUND" --enable-logging=stderr --v=0 \
  --virtual-time-budget=10000 --dump-dom "file://$page" >"$work/dom.html" 2>"$work/log.txt"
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
if grep -q ':CONSOLE' "$work/log.txt"; then
  echo "check_report_page.sh: $page: console messages:" >&2
  grep ':CONSOLE' "$work/log.txt" >&2
  result=1
fi
if [[ $result -eq 0 ]]; then
  echo "check_report_page.sh: $page: $images images loaded, no console messages"
fi
exit $result

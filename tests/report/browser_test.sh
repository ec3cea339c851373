#!/usr/bin/env bash
# Headless Chromium opens report.html of a run, a battery and a sweep from file://: no console
# message (the page logs none; a script error, a broken figure or a blocked network load logs
# one), every figure it promises (body data-figures) present in the DOM with a decoded image of
# non-zero size (the page's own check: data-figures-ok, data-errors), and a screenshot written
# (kept in the build tree for whoever changes the report to look at). As root Chromium needs
# --no-sandbox; --disable-dev-shm-usage because a chroot (scripts/check-fresh-debian) may lack
# /dev/shm.
#   browser_test.sh FORMSIM SRC_DIR OUT_DIR
set -uo pipefail
bin=$1 src=$2 out=$3
. "$(dirname "$0")/make_outputs.sh"
fail() { echo "FAIL: $*"; exit 1; }

chrome=$(command -v chromium || command -v chromium-browser) ||
  fail "chromium is not installed (./scripts/setup installs it)"
flags=(--headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage
  --virtual-time-budget=5000)
make_outputs "$bin" "$src" "$out" || fail "making the outputs"

check() { # kind, minimum figures
  local kind=$1 min=$2 html="$out/$1/report.html"
  [ -s "$html" ] || fail "$kind: no report.html"
  local dom="$out/$kind.dom.html" log="$out/$kind.chromium.log" shot="$out/$kind.png"
  "$chrome" "${flags[@]}" --enable-logging=stderr --v=0 --dump-dom "file://$(realpath "$html")" \
    >"$dom" 2>"$log" ||
    fail "$kind: chromium --dump-dom failed: $(tail -3 "$log")"
  if grep -q "CONSOLE" "$log"; then fail "$kind: console messages: $(grep CONSOLE "$log")"; fi
  local body promised ok errors in_dom
  body=$(grep -o '<body[^>]*>' "$dom" | head -1)
  promised=$(sed -n 's/.*data-figures="\([0-9]*\)".*/\1/p' <<<"$body")
  ok=$(sed -n 's/.*data-figures-ok="\([0-9]*\)".*/\1/p' <<<"$body")
  errors=$(sed -n 's/.*data-errors="\([0-9]*\)".*/\1/p' <<<"$body")
  in_dom=$(grep -o '<figure class="fig"' "$dom" | wc -l)
  [ -n "$ok" ] || fail "$kind: the page's check did not run: $body"
  [ "$errors" = 0 ] || fail "$kind: $errors script or figure errors: $body"
  [ "$promised" -ge "$min" ] || fail "$kind: $promised figures, expected at least $min"
  [ "$in_dom" = "$promised" ] || fail "$kind: $in_dom figures in the DOM, $promised promised"
  [ "$ok" = "$promised" ] || fail "$kind: $ok of $promised figures decoded with non-zero size"
  "$chrome" "${flags[@]}" --hide-scrollbars --window-size=1280,2400 --screenshot="$shot" \
    "file://$(realpath "$html")" >>"$log" 2>&1 || fail "$kind: screenshot failed"
  local size
  size=$(stat -c %s "$shot" 2>/dev/null || echo 0)
  [ "$size" -gt 30000 ] || fail "$kind: screenshot $shot is $size bytes"
  echo "$kind: $ok/$promised figures, screenshot $shot ($size bytes)"
}

check run 4
check battery 3
check sweep 3
echo PASS

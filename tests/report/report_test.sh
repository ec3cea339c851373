#!/usr/bin/env bash
# `formsim report` as a user runs it: the figures of a run, a battery and a sweep in SVG, PNG and
# PDF, the same bytes when made again, a failed run linked to its own report, exit 2 for a
# directory that is none of the three, exit 1 with the reason when python3 cannot be run or has
# no matplotlib, and a batch whose report fails keeping its exit status and outputs.
#   report_test.sh FORMSIM SRC_DIR OUT_DIR
set -uo pipefail
bin=$1 src=$2 out=$3
. "$(dirname "$0")/make_outputs.sh"
fail() { echo "FAIL: $*"; exit 1; }

make_outputs "$bin" "$src" "$out" || fail "making the outputs"
for f in trajectories formation link-errors bearing-errors; do
  for ext in svg png pdf; do [ -s "$out/run/figures/$f.$ext" ] || fail "run: no $f.$ext"; done
done
for f in paper-table-1 paper-table-4 success; do
  [ -s "$out/battery/figures/$f.png" ] || fail "battery: no $f.png"
done
[ -s "$out/sweep/figures/heatmap-3.svg" ] || fail "sweep: no heatmap"
grep -q '"obstacles": \[' "$out/run/world.json" || fail "run: world.json without obstacles"
grep -q '^t,id,friend,distance_error_m,bearing_error_rad$' "$out/run/links.csv" || fail "links.csv"
grep -q 'http' <(grep -v 'xmlns' "$out/run/report.html" | grep -o 'src="http[^"]*"') &&
  fail "run: report.html loads from the network"

# The sweep figures' own statistics (perception split by stats.py) agree with report.json's.
python=${FORMSIM_PYTHON:-/usr/bin/python3}
"$python" "$(dirname "$0")/stats_agree.py" "$(dirname "$bin")/../../python" "$out/sweep" ||
  fail "stats.py and report.json disagree"

# Deterministic: made again, every byte is the same.
sums() { (cd "$out/$1" && md5sum report.html figures/*); }
for kind in run battery sweep; do
  before=$(sums $kind)
  "$bin" report "$out/$kind" -q || fail "$kind: report again"
  [ "$before" = "$(sums $kind)" ] || fail "$kind: report.html or figures differ when made again"
done

# The sweep's runs at 12 s of follow-n2 succeed; one cut to 1 s fails and gets its own report.
failed_dir=$out/battery/runs/t1-diamond-n4/seed-9
"$bin" run "$src/worlds/follow-n2.yaml" --out "$failed_dir" -q --set duration.max_sim_s=1 ||
  fail "short run"
"$bin" report "$out/battery" -q || fail "battery report with a failed run"
grep -q 'href="runs/t1-diamond-n4/seed-9/report.html"' "$out/battery/report.html" ||
  fail "battery: the failed run is not linked to its report"
[ -s "$out/battery/runs/t1-diamond-n4/seed-9/report.html" ] || fail "the failed run has no report"

# None of run, battery, sweep: exit 2 with the reason.
mkdir -p "$out/empty"
msg=$("$bin" report "$out/empty" 2>&1); rc=$?
[ $rc = 2 ] || fail "empty dir: exit $rc, expected 2: $msg"
grep -q "is not a formsim output directory" <<<"$msg" || fail "empty dir message: $msg"
msg=$("$bin" report "$out/does-not-exist" 2>&1); rc=$?
[ $rc = 2 ] || fail "missing dir: exit $rc, expected 2"

# No matplotlib (a stand-in package that fails to import): exit 1 naming the packages.
mkdir -p "$out/nompl/matplotlib"
echo 'raise ImportError("no matplotlib (stand-in)")' >"$out/nompl/matplotlib/__init__.py"
msg=$(PYTHONPATH="$out/nompl" "$bin" report "$out/run" 2>&1); rc=$?
[ $rc = 1 ] || fail "no matplotlib: exit $rc, expected 1: $msg"
grep -q "needs python3-matplotlib and python3-numpy" <<<"$msg" ||
  fail "no matplotlib message: $msg"
"$bin" --help | grep -q "report" || fail "formsim --help does not list report"
"$bin" report --help | grep -q "DIR\|dir" || fail "formsim report --help"

# No python: exit 1 with the packages to install; a battery keeps its exit status and outputs.
msg=$(FORMSIM_PYTHON=/nonexistent/python3 "$bin" report "$out/run" 2>&1); rc=$?
[ $rc = 1 ] || fail "no python: exit $rc, expected 1: $msg"
grep -q "python3-matplotlib" <<<"$msg" || fail "no python message: $msg"
msg=$(FORMSIM_PYTHON=/nonexistent/python3 "$bin" battery "$src/worlds/follow-n2.yaml" --seeds 1 \
  -q --out "$out/nopy" --set duration.max_sim_s=1 2>&1); rc=$?
[ $rc = 0 ] || fail "battery with a failing report: exit $rc, expected the battery's 0: $msg"
grep -q "warning: the HTML report" <<<"$msg" || fail "battery: no warning: $msg"
[ -s "$out/nopy/report.md" ] && [ -s "$out/nopy/runs.csv" ] || fail "battery outputs lost"
[ ! -e "$out/nopy/report.html" ] || fail "report.html without python"
"$bin" battery "$src/worlds/follow-n2.yaml" --seeds 1 -q --out "$out/norep" --no-report \
  --set duration.max_sim_s=1 || fail "battery --no-report"
[ ! -e "$out/norep/report.html" ] || fail "--no-report wrote report.html"
echo PASS

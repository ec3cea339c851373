#!/bin/sh
# End to end, as a user outside the tree: install formsim to a fresh prefix, build
# examples/cpp against it with find_package(formsim), and run follow-n2 with the example's
# plugin as robot 2's controller; the run must succeed.
#   install_example_test.sh CMAKE BUILD_DIR SOURCE_DIR GENERATOR
set -eu
cmake=$1 build=$2 src=$3 generator=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/formsim_install_test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
for f in bin/formsim include/formsim/plugin.h include/formsim/trial.h \
         lib/cmake/formsim/formsimConfig.cmake lib/cmake/formsim/formsimConfigVersion.cmake; do
  [ -e "$tmp/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done

"$cmake" -S "$src/examples/cpp" -B "$tmp/example" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
"$cmake" --build "$tmp/example" >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }

"$tmp/prefix/bin/formsim" run "$src/worlds/follow-n2.yaml" --out "$tmp/out" -q \
  --controller "2=plugin:$tmp/example/libcentre_follower.so"
cat "$tmp/out/summary.json" | grep -E '"(success|failure_reason|ft2_m|pct_in_formation_after_ft2)"' -A0
grep -q '"success": true' "$tmp/out/summary.json" || { echo "the follower did not succeed"; exit 1; }

# The installed binary finds its video module (P/lib/formsim) and writes a whole MP4.
"$tmp/prefix/bin/formsim" run "$src/worlds/follow-n2.yaml" --out "$tmp/video" -q \
  --set duration.max_sim_s=2 --video "$tmp/video/trial.mp4"
[ -s "$tmp/video/trial.mp4" ] || { echo "the installed formsim wrote no video"; exit 1; }
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
  -of csv=p=0 "$tmp/video/trial.mp4")
[ "$frames" -gt 0 ] || { echo "the installed formsim's video has no frames"; exit 1; }

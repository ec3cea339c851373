# Sourced by the report tests: make_outputs FORMSIM SRC DIR writes a short run (DIR/run, with
# --report), a tiny battery (DIR/battery: 2 paper worlds x 1 seed, short) and a tiny sweep
# (DIR/sweep: 2 levels x both perception paths x 2 seeds), each with its report.
make_outputs() {
  local bin=$1 src=$2 dir=$3
  rm -rf "$dir" && mkdir -p "$dir"
  "$bin" run "$src/worlds/paper/t5-diamond-obstacles-n4.yaml" --out "$dir/run" --report -q \
    --set duration.max_sim_s=25 || return 1
  local paper=$src/worlds/paper
  "$bin" battery "$paper/t1-diamond-n4.yaml" "$paper/t4-line-to-diamond-n4.yaml" --seeds 1 \
    -j 2 -q --out "$dir/battery" --set duration.max_sim_s=12 || return 1
  cat >"$dir/tiny.yaml" <<SPEC
name: tiny
worlds: [$src/worlds/follow-n2.yaml]
seeds: 2
set: {duration.conductor_travel_m: 4, duration.max_sim_s: 12}
factors:
  camera.effects.read_noise_dn: [0, 30]
  perception: [vision, oracle]
SPEC
  "$bin" sweep "$dir/tiny.yaml" -j 2 -q --out "$dir/sweep" || return 1
}

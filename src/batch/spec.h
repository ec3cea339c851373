#pragma once
// The spec of `formsim sweep SPEC.yaml`: a plan (batch/plan.h) with factors, read strictly like
// a world file (unknown keys, bad types: file:line:col errors, all in one pass):
//
//   name: noise                                  # optional, default: the file's stem
//   worlds: [../worlds/demo-diamond-n4.yaml]      # relative to the spec file
//   seeds: 5                                     # seeds 1..5, or a list [1, 2, 7]
//   set: {duration.max_sim_s: 60}                # fixed overrides of every run (optional)
//   factors:                                     # every combination of every factor's levels
//     camera.effects.read_noise_dn: [0, 10, 20, 30, 40]
//     perception: [vision, oracle]
//
// sweeps/README.md describes the format.
#include <filesystem>
#include <optional>
#include <string>

#include "batch/plan.h"
#include "core/diagnostics.h"

namespace formsim::batch {

// Parses a spec's text (`file` names it in diagnostics and anchors relative world paths).
// Checks keys, types, that world files exist and have distinct names, distinct seeds and
// levels, no factor also in `set`; with check_overrides, also validate_sweep_overrides() on what
// parsed. Every error goes to diags, sorted by place; nullopt if any.
std::optional<Plan> parse_sweep_spec(const std::string& text, const std::filesystem::path& file,
                                     Diagnostics& diags, bool check_overrides = false);
std::optional<Plan> load_sweep_spec(const std::filesystem::path& file, Diagnostics& diags,
                                    bool check_overrides = false);

// Loads every world with the fixed overrides, then with each factor level added, so that a
// misspelt key or a bad value fails before anything runs. Errors caused by an override are
// located at the spec entry that made it (a factor's key when every level fails alike, else
// the level); errors in a world file itself keep their place. Returns diags' ok-ness.
bool validate_sweep_overrides(const Plan& spec, Diagnostics& diags);

}  // namespace formsim::batch

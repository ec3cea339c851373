// batch::parse_sweep_spec with check_overrides: the spec's keys and types, then every world it
// names loaded with its fixed overrides and each factor level. Input: the spec's YAML text; it
// is parsed as if it lay at <scratch>/a/b/spec.yaml, where "../worlds/..." names the
// repository's worlds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "batch/spec.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Diagnostics diags;
  const auto plan = batch::parse_sweep_spec(text, fuzz::Scratch::get().dir() / "spec.yaml", diags,
                                            /*check_overrides=*/true);
  if (plan.has_value() == !diags.ok()) __builtin_trap();
  (void)diags.format_all();
  return 0;
}

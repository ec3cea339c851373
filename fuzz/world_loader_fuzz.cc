// io::load_world on a world file and its --set overrides. Input: the world's YAML text, then
// optionally kSeparator and one override ("dotted.key=value") per line. The world is written to
// the scratch dir, so its robot_model path resolves to the repository's models.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "io/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim;
  const std::vector<std::string> parts = fuzz::split_parts(data, size);
  const std::vector<std::string> overrides =
      parts.size() > 1 ? fuzz::lines_of(parts[1]) : std::vector<std::string>{};
  const auto path = fuzz::Scratch::get().write("world.yaml", parts[0]);
  Diagnostics diags;
  const auto world = io::load_world(path, overrides, diags);
  // The loader's contract: a world, or at least one error; never both missing.
  if (!world && diags.ok()) __builtin_trap();
  if (world && !diags.ok()) __builtin_trap();
  (void)diags.format_all();
  return 0;
}

#include "core/helper_module.h"

#include <dlfcn.h>

#include <system_error>

namespace formsim {
namespace fs = std::filesystem;

std::vector<fs::path> helper_module_candidates(const std::string& file,
                                               const fs::path& build_subdir) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return candidates;
  const auto add_beside = [&](const fs::path& dir, const fs::path& installed) {
    candidates.push_back((dir / "../.." / build_subdir / file).lexically_normal());
    candidates.push_back((dir / installed / file).lexically_normal());
  };
  add_beside(exe.parent_path(), "../lib/formsim");
  // The object this code is linked into: the executable itself, or libformsim.so.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&helper_module_candidates), &info) && info.dli_fname) {
    const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname), ec);
    if (!ec && lib != exe) add_beside(lib.parent_path(), "formsim");
  }
  return candidates;
}

std::optional<fs::path> find_helper_module(const std::string& file, const fs::path& build_subdir,
                                           std::vector<fs::path>* searched) {
  auto candidates = helper_module_candidates(file, build_subdir);
  std::optional<fs::path> found;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) {
      found = c;
      break;
    }
  }
  if (searched) *searched = std::move(candidates);
  return found;
}

}  // namespace formsim

#pragma once
// What the fuzz targets share: the input split into parts, and one scratch directory per process
// under the system temp dir (removed at exit) where the parts are written as files, since the
// loaders read files. The scratch dir links the repository's models/, worlds/ and sweeps/ (and
// the io tests' robot/ and meshes/) at two depths so that the seeds' relative paths
// ("../models/...", "../../models/...", "../worlds/...", "../robot/...") resolve from a file
// written at <scratch>/a/b/.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace formsim::fuzz {

// Separates the parts of one input (a line of its own); the seed scripts use it too.
inline constexpr std::string_view kSeparator = "\n#---8<---\n";

// The input cut at every kSeparator (always at least one part).
inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = all.find(kSeparator, start);
    if (at == std::string_view::npos) break;
    parts.emplace_back(all.substr(start, at - start));
    start = at + kSeparator.size();
  }
  parts.emplace_back(all.substr(start));
  return parts;
}

// Non-empty lines of `text`.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

class Scratch {
 public:
  // The process's scratch dir; made on first use, removed when the process exits normally
  // (libFuzzer ends with exit() after -max_total_time / -runs; a crash leaves it for inspection).
  static Scratch& get() {
    static Scratch s;
    return s;
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  // <scratch>/a/b: where inputs are written.
  const std::filesystem::path& dir() const { return dir_; }

  // Writes `text` to dir()/name (replacing what an earlier input left there).
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
    return p;
  }

 private:
  Scratch() {
    std::string templ = (std::filesystem::temp_directory_path() / "formsim-fuzz-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) std::abort();
    root_ = templ;
    dir_ = root_ / "a" / "b";
    std::filesystem::create_directories(dir_);
    const std::filesystem::path src = FORMSIM_SOURCE_DIR;
    const std::pair<const char*, std::filesystem::path> links[] = {
        {"models", src / "models"},
        {"worlds", src / "worlds"},
        {"sweeps", src / "sweeps"},
        {"robot", src / "tests/io/data/robot"},
        {"meshes", src / "tests/io/data/meshes"}};
    for (const auto& [name, target] : links) {
      std::filesystem::create_directory_symlink(target, root_ / name);
      std::filesystem::create_directory_symlink(target, root_ / "a" / name);
    }
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);  // removes the links, never what they point to
  }

  std::filesystem::path root_;
  std::filesystem::path dir_;
};

}  // namespace formsim::fuzz

#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// never sees a half-written file and an interrupted run leaves the previous file intact.
#include <filesystem>
#include <string_view>

namespace formsim::io {

// Throws formsim::Error with the path and errno text on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace formsim::io

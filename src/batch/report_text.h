#pragma once
// Text helpers of the reports and the progress line: fixed and shortest number formatting, CSV
// and Markdown escaping, durations, reading a whole file.
#include <filesystem>
#include <optional>
#include <string>

namespace formsim::batch {

std::string fixed(double v, int decimals);   // "%.*f"
std::string shortest(double v);              // shortest text that reads back as the same double
std::string csv_cell(const std::string& s);  // quoted when it holds , " or a line break
std::string csv_num(const std::optional<double>& v);  // shortest, or empty
std::string md_escape(const std::string& s);          // '|' escaped, line breaks to spaces
std::string world_stem(const std::filesystem::path& p);
std::string read_text(const std::filesystem::path& p);  // the whole file; empty if unreadable
std::string duration_text(double seconds);              // "45s", "3m07s", "2h05m"

}  // namespace formsim::batch

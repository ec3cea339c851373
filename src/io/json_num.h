#pragma once
// Numbers in the JSON outputs (summary.json, report.json): an optional value is its number, or
// null when absent.
#include <nlohmann/json.hpp>
#include <optional>

namespace formsim::io {

nlohmann::ordered_json json_num(const std::optional<double>& v);

}  // namespace formsim::io

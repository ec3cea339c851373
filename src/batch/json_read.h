#pragma once
// Reading the JSON that batch consumes (summary.json, the paper's tables): typed lookups that
// throw formsim::Error saying what is wrong.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace formsim::batch::json {

using Json = nlohmann::ordered_json;

// A document that must be an object.
Json parse_object(std::string_view json_text);
// The key's number; nullopt when absent or null.
std::optional<double> opt_number(const Json& j, const char* key);
// The key's value; throws when absent.
const Json& required(const Json& j, const char* key);
// The key's string; empty when absent or not a string.
std::string opt_string(const Json& j, const char* key);

}  // namespace formsim::batch::json

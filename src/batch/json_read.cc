#include "batch/json_read.h"

#include "core/diagnostics.h"

namespace formsim::batch::json {

Json parse_object(std::string_view json_text) {
  Json j;
  try {
    j = Json::parse(json_text.begin(), json_text.end());
  } catch (const std::exception& e) {
    throw Error(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error("not a JSON object");
  return j;
}

std::optional<double> opt_number(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) throw Error(std::string("'") + key + "' is not a number");
  return it->get<double>();
}

const Json& required(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(std::string("no '") + key + "'");
  return *it;
}

std::string opt_string(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace formsim::batch::json

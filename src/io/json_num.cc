#include "io/json_num.h"

namespace formsim::io {

nlohmann::ordered_json json_num(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace formsim::io

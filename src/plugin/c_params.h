#pragma once
// Plugin parameters as the C ABI takes them: pointers into `params`, valid while it lives.
#include <vector>

#include "formsim/controller.h"
#include "formsim/plugin.h"

namespace formsim::plugin {

inline std::vector<formsim_param> c_params(const PluginParams& params) {
  std::vector<formsim_param> out;
  out.reserve(params.size());
  for (const auto& [key, value] : params) out.push_back({key.c_str(), value.c_str()});
  return out;
}

// The plugin's message, or `fallback` when it wrote none. The buffer's last byte is forced to
// NUL first: a plugin that ignored error_size must not make us read past it.
inline std::string plugin_message(char* error, std::size_t size, const char* fallback) {
  error[size - 1] = '\0';
  return error[0] ? std::string(error) : std::string(fallback);
}

}  // namespace formsim::plugin

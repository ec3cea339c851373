#pragma once
// The message a call throws as formsim::Error, for the plugin tests' exact-message checks.
#include <string>

#include "formsim/error.h"

namespace formsim::plugin {

// What `f` throws as formsim::Error, or "" when it returns.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace formsim::plugin

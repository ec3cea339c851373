#include "core/diagnostics.h"

namespace formsim {

std::string Diagnostic::format() const {
  std::string s = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    s += ':' + std::to_string(where.line);
    if (where.col > 0) s += ':' + std::to_string(where.col);
  }
  s += ": error: ";
  s += message;
  return s;
}

void Diagnostics::error(SourceLocation where, std::string message) {
  items_.push_back({std::move(where), std::move(message)});
}

std::string Diagnostics::format_all() const {
  std::string out;
  for (const auto& d : items_) out += d.format() + '\n';
  return out;
}

}  // namespace formsim

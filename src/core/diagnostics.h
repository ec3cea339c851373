#pragma once
// Errors with a source location, collected so that a whole input is checked in one pass.
#include <stdexcept>
#include <string>
#include <vector>

#include "formsim/error.h"

namespace formsim {

struct SourceLocation {
  std::string file;
  int line = 0;  // 1-based; 0 means unknown
  int col = 0;   // 1-based; 0 means unknown
};

struct Diagnostic {
  SourceLocation where;
  std::string message;

  // "file:line:col: error: message" (line/col omitted when unknown).
  std::string format() const;
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string message);
  bool ok() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  // One line per diagnostic, each ending in '\n'.
  std::string format_all() const;

 private:
  std::vector<Diagnostic> items_;
};

// formsim::Error (formsim/error.h, public) is thrown where an error cannot be collected (e.g. a
// failing GL call); the message is one line.

}  // namespace formsim

#pragma once
// The errors the public API throws.
#include <stdexcept>
#include <string>

namespace formsim {

// A failure that is no fault of the input (I/O, EGL, a plugin's own error); one line.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input (a world file, an override, a plugin that cannot be loaded): what() holds every
// problem found, one "file:line:col: error: ..." line each. The command line exits 2 on it.
class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace formsim

#pragma once
#include <stdexcept>

namespace formsim::batch {

// Bad arguments to a battery or a sweep (the command exits with status 2); the message is one
// line.
class ArgError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace formsim::batch

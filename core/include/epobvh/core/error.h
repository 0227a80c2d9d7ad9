#pragma once

#include <stdexcept>
#include <string>

namespace epobvh {

// Bad input: a malformed file, a wrong option, an impossible request. The message names the file,
// line or option; the CLI prints it and exits non-zero.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace epobvh

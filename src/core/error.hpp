#pragma once
#include <stdexcept>
#include <string>

namespace micpdem {

// An error a user caused (bad scenario, bad file, impossible request). The message is one line that
// says what was wrong, where, and what would be valid; the CLI prints it and exits non-zero.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace micpdem

#pragma once
#include <stdexcept>
#include <string>

namespace micpdem {

// An error a user caused (bad scenario, bad file, impossible request). The message is one line that
// says what was wrong, where, and what would be valid; the CLI prints it and exits non-zero.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(one_line(message)) {}

  // The message with every control character (a newline in a quoted value, say) made a space,
  // so that the one-line promise holds whatever the input held.
  static std::string one_line(std::string text) {
    for (char& c : text) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    }
    return text;
  }
};

}  // namespace micpdem

#include "core/state_hash.hpp"

#include <fmt/format.h>

namespace micpdem {
std::string StateHash::hex() const {
  return fmt::format("{:016x}", value_);
}
}  // namespace micpdem

#pragma once
#include <fmt/format.h>

#include "run/run_log.hpp"

namespace micpdem {

// The program's run log: lines to stdout, warnings to stderr as "warning: ...".
class ConsoleRunLog final : public RunLog {
 public:
  void info(const std::string& line) override { fmt::print("{}\n", line); }
  void warning(const std::string& message) override {
    fmt::print(stderr, "warning: {}\n", message);
  }
};

}  // namespace micpdem

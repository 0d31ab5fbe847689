#pragma once
#include <string>
#include <vector>

namespace micpdem {

// Where the run's components send their lines: the program decides where they go (app/ prints
// them; a test keeps them). Library code never prints.
class RunLog {
 public:
  virtual ~RunLog() = default;
  virtual void info(const std::string& line) = 0;        // a set-up or event line
  virtual void warning(const std::string& message) = 0;  // something the user should look at
};

// Keeps the lines (tests, and callers that report them later).
class RunLogLines final : public RunLog {
 public:
  void info(const std::string& line) override { info_lines.push_back(line); }
  void warning(const std::string& message) override { warnings.push_back(message); }
  std::vector<std::string> info_lines, warnings;
};

}  // namespace micpdem

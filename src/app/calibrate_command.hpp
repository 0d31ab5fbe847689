#pragma once
#include <filesystem>

namespace micpdem {

struct CalibrateOptions {
  std::filesystem::path calibration;  // the calibration file (docs/calibration.md)
  std::filesystem::path out;          // evaluations.csv, evaluations/, best/, calibration.json
  int jobs = 1;                       // runs at once (child processes)
  int threads_per_job = 0;            // OpenMP threads of each run; 0: hardware / jobs
  bool quiet = false;                 // no progress lines
};

// `micpdem calibrate`. Returns 0 when a best point was found, 1 when no evaluation completed or
// the results could not be written, 2 on bad input (nothing written).
int calibrate_command(const CalibrateOptions& options);

}  // namespace micpdem

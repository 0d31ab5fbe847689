#pragma once
#include <filesystem>
#include <set>
#include <string>

namespace micpdem {

class StateArchive;

// The --out folder of `micpdem run`: one run's results only (docs/reliability.md).
//
// A run lists every file it writes in run_files.txt (at the start, at each snapshot and at the
// end), so that `--overwrite` deletes exactly the previous run's files and nothing a user put
// there. A folder holds a run's results when it has run_files.txt, summary.json or history.csv.
inline constexpr const char* kRunFilesName = "run_files.txt";

// The file in `folder` that shows a run's results are there, or "" when there is none.
std::string previous_run_marker(const std::filesystem::path& folder);

// Throws InputError (one line, naming `folder`) when `folder` holds a run's results and
// `overwrite` is false. Touches nothing.
void check_result_folder(const std::filesystem::path& folder, bool overwrite);

// Deletes the previous run's files in `folder`: those listed in its run_files.txt, plus the
// names that only micpdem writes (summary.json, history.csv, final_particles.txt, the .pvd
// collections and their _NNNNNNNNN.vtu snapshots, temporary files of an interrupted write), so
// that a run killed before it listed a file still leaves nothing behind. Never a folder, never a
// path outside `folder`. Returns the number of files deleted.
std::size_t remove_previous_results(const std::filesystem::path& folder);

// The plain files directly in `folder` (names only); empty when it does not exist.
std::set<std::string> folder_files(const std::filesystem::path& folder);

// For --resume: deletes the files of this run (listed in run_files.txt, or names only micpdem
// writes) that are not in `kept`, the folder's files when the checkpoint was written, so that
// snapshots and final files written after the checkpoint do not outlive it. Returns the count.
std::size_t remove_files_written_after(const std::filesystem::path& folder,
                                       const std::set<std::string>& kept);

// Keeps run_files.txt of the current run: the plain files of the folder that were not there
// when the run started (plus summary.json and history.csv, which a run always owns).
class RunFileList {
 public:
  explicit RunFileList(std::filesystem::path folder);
  // Rewrites run_files.txt atomically from what the folder holds now.
  void write() const;
  // The user's files (there before the run started), io/checkpoint.cpp.
  void checkpoint(StateArchive& archive);

 private:
  std::filesystem::path folder_;
  std::set<std::string> before_;  // the user's files: there before the run
};

}  // namespace micpdem

#include "io/result_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace micpdem {

namespace {

// The plain files directly in `folder` (names only); empty when it does not exist.
std::set<std::string> plain_files(const std::filesystem::path& folder) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    std::error_code type_ec;
    if (entry.is_regular_file(type_ec) && !entry.is_symlink(type_ec)) {
      names.insert(entry.path().filename().string());
    }
  }
  return names;
}

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// Names only micpdem run writes, whatever the scenario: see remove_previous_results().
bool written_only_by_micpdem(const std::string& name) {
  static const std::set<std::string> fixed = {"summary.json",  "history.csv", "final_particles.txt",
                                              kRunFilesName,   "cracks.csv",  "cracks.vtu",
                                              "checkpoint.bin"};
  if (fixed.count(name)) return true;
  static const std::vector<std::string> collections = {"particles", "contacts", "bonds",
                                                       "damage_pairs"};
  for (const std::string& prefix : collections) {
    if (name == prefix + ".pvd") return true;
    // prefix_NNNNNNNNN.vtu
    const std::string head = prefix + "_";
    if (name.size() == head.size() + 9 + 4 && name.compare(0, head.size(), head) == 0 &&
        name.compare(name.size() - 4, 4, ".vtu") == 0 && all_digits(name.substr(head.size(), 9))) {
      return true;
    }
  }
  // NAME.tmp.PID: an atomic write cut short (core/atomic_file.cpp).
  const std::size_t tmp = name.rfind(".tmp.");
  return tmp != std::string::npos && tmp > 0 && all_digits(name.substr(tmp + 5));
}

// A name from run_files.txt that may be deleted: a plain name in the folder, no path.
bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

}  // namespace

std::string previous_run_marker(const std::filesystem::path& folder) {
  for (const char* name : {kRunFilesName, "summary.json", "history.csv"}) {
    std::error_code ec;
    if (std::filesystem::exists(folder / name, ec)) return name;
  }
  return "";
}

void check_result_folder(const std::filesystem::path& folder, bool overwrite) {
  std::error_code ec;
  if (std::filesystem::exists(folder, ec) && !std::filesystem::is_directory(folder, ec)) {
    throw InputError(fmt::format("--out {}: is a file, not a folder: give a folder for the results",
                                 folder.string()));
  }
  if (overwrite) return;
  const std::string marker = previous_run_marker(folder);
  if (marker.empty()) return;
  throw InputError(fmt::format(
      "--out {}: holds the results of another run ({}): give a new folder, or --overwrite to "
      "delete that run's files first",
      folder.string(), marker));
}

std::set<std::string> folder_files(const std::filesystem::path& folder) {
  return plain_files(folder);
}

std::size_t remove_previous_results(const std::filesystem::path& folder) {
  return remove_files_written_after(folder, {});
}

std::size_t remove_files_written_after(const std::filesystem::path& folder,
                                       const std::set<std::string>& kept) {
  std::set<std::string> listed;
  std::ifstream list(folder / kRunFilesName);
  for (std::string line; std::getline(list, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (plain_name(line)) listed.insert(line);
  }
  std::size_t removed = 0;
  for (const std::string& name : plain_files(folder)) {
    if (kept.count(name) || (!listed.count(name) && !written_only_by_micpdem(name))) continue;
    std::error_code ec;
    if (std::filesystem::remove(folder / name, ec)) ++removed;
  }
  return removed;
}

RunFileList::RunFileList(std::filesystem::path folder)
    : folder_(std::move(folder)), before_(plain_files(folder_)) {}

void RunFileList::write() const {
  std::string text =
      "# Files written by micpdem run into this folder; 'micpdem run --overwrite' deletes them "
      "(and only them) before a new run.\n";
  for (const std::string& name : plain_files(folder_)) {
    if (name == kRunFilesName) continue;
    if (before_.count(name) && name != "summary.json" && name != "history.csv") continue;
    if (name.find('\n') != std::string::npos) continue;
    text += name + '\n';
  }
  write_file_atomically(folder_ / kRunFilesName, text);
}

}  // namespace micpdem

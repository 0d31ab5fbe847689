#include "core/process.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"

namespace micpdem {

namespace {


int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

ChildProcess start_process(const std::vector<std::string>& argv,
                           const std::filesystem::path& working_directory,
                           const std::optional<std::filesystem::path>& log_file,
                           const std::vector<std::string>& environment) {
  if (argv.empty()) throw std::runtime_error("start_process: no program given");
  // Everything the child needs is prepared before fork(): after it only async-signal-safe calls.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string folder = working_directory.string();
  const std::string log = log_file ? log_file->string() : std::string();
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& extra : environment) replaced |= extra.substr(0, extra.find('=')) == name;
    if (!replaced) env.push_back(*e);
  }
  for (const std::string& extra : environment) env.push_back(const_cast<char*>(extra.c_str()));
  env.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    throw std::runtime_error(std::string("cannot start ") + argv[0] + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, STDIN_FILENO);
    if (!log.empty()) {
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out < 0) ::_exit(127);
      ::dup2(out, STDOUT_FILENO);
      ::dup2(out, STDERR_FILENO);
    }
    if (!folder.empty() && ::chdir(folder.c_str()) != 0) ::_exit(127);
    ::execvpe(args[0], args.data(), env.data());
    ::_exit(127);
  }
  return ChildProcess{pid};
}

int wait_for(ChildProcess child) {
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  return exit_code_of(status);
}

std::pair<std::size_t, int> wait_for_any(const std::vector<ChildProcess>& children) {
  if (children.empty()) throw std::runtime_error("wait_for_any: no process to wait for");
  // Waiting on each pid in turn (WNOHANG) would spin; waitpid(-1) could reap a process that
  // another part of the program waits for. So: block on any child, keep only ours.
  while (true) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for child processes: ") + std::strerror(errno));
    }
    for (std::size_t i = 0; i < children.size(); ++i) {
      if (children[i].pid == pid) return {i, exit_code_of(status)};
    }
  }
}

std::optional<std::filesystem::path> find_executable(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) == 0) return std::filesystem::path(name);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string folders(path);
  std::size_t begin = 0;
  while (begin <= folders.size()) {
    std::size_t end = folders.find(':', begin);
    if (end == std::string::npos) end = folders.size();
    const std::string folder = folders.substr(begin, end - begin);
    if (!folder.empty()) {
      const std::filesystem::path candidate = std::filesystem::path(folder) / name;
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec) &&
          ::access(candidate.c_str(), X_OK) == 0) {
        return candidate;
      }
    }
    begin = end + 1;
  }
  return std::nullopt;
}

std::filesystem::path own_executable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find the running program (/proc/self/exe): " + ec.message());
  return self;
}

int available_hardware_threads() {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof(mask), &mask) == 0) return std::max(1, CPU_COUNT(&mask));
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  return online > 0 ? static_cast<int>(online) : 1;
}

int choose_threads_per_job(int jobs, int threads_per_job, const char* option) {
  const int hardware = available_hardware_threads();
  if (threads_per_job < 0) {
    throw InputError(fmt::format("{} {}: must be an integer >= 1 (or 0: {} hardware threads / "
                                 "jobs)",
                                 option, threads_per_job, hardware));
  }
  if (threads_per_job == 0) return std::max(1, hardware / std::max(1, jobs));
  if (threads_per_job > 1 && static_cast<long>(jobs) * threads_per_job > hardware) {
    throw InputError(fmt::format(
        "{} {} with --jobs {}: {} threads on {} hardware threads; multi-threaded runs that share "
        "cores slow each other down (use {} {} or leave it out)",
        option, threads_per_job, jobs, static_cast<long>(jobs) * threads_per_job, hardware, option,
        std::max(1, hardware / std::max(1, jobs))));
  }
  return threads_per_job;
}

}  // namespace micpdem

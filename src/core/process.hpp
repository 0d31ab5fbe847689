#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace micpdem {

// Child processes for the tools that drive other programs (gnuplot for plots, micpdem itself for
// the cases of a sweep). POSIX fork/exec: no shell, so arguments need no quoting.

struct ChildProcess {
  int pid = -1;
};

// Starts `argv[0]` (a path, or a name looked up in PATH) with the arguments argv[1..] in the
// folder `working_directory` (empty: the current one). Standard input is /dev/null so that a
// child never waits for a terminal; standard output and error go to `log_file` (created or
// truncated) when it is given, else they are inherited. `environment` ("NAME=value" entries) is
// added to the inherited environment, replacing variables of the same name. Throws
// std::runtime_error when the process cannot be created; a program that cannot be executed shows
// as exit code 127.
ChildProcess start_process(const std::vector<std::string>& argv,
                           const std::filesystem::path& working_directory = {},
                           const std::optional<std::filesystem::path>& log_file = std::nullopt,
                           const std::vector<std::string>& environment = {});

// Waits for `child` and returns its exit code; a child killed by a signal gives 128 + the signal.
int wait_for(ChildProcess child);

// Waits until one of `children` ends; returns its index in `children` and its exit code (as
// wait_for). Other processes that end meanwhile are not this call's business and are left alone.
std::pair<std::size_t, int> wait_for_any(const std::vector<ChildProcess>& children);

// The full path of an executable `name` found in PATH (or `name` itself when it holds a '/' and
// is executable); nullopt when there is none.
std::optional<std::filesystem::path> find_executable(const std::string& name);

// The path of the running executable (/proc/self/exe), for starting more of the same program.
std::filesystem::path own_executable();

// The hardware threads this process may run on (its CPU affinity mask, so taskset and cpusets
// count), at least 1.
int available_hardware_threads();

// The OpenMP threads of each of `jobs` child runs: `threads_per_job`, or when it is 0, as many as
// fit (available hardware threads / jobs, at least 1). Throws InputError when it is negative, or
// above 1 with jobs x threads above the hardware threads: multi-threaded runs that share cores
// wait for each other's descheduled threads at every step. (Single-threaded jobs beyond the cores
// merely take turns.) `option` names the option in the message.
int choose_threads_per_job(int jobs, int threads_per_job, const char* option = "--threads-per-job");


}  // namespace micpdem

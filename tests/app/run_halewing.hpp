#pragma once
// One way for the app tests to run the halewing executable: `halewing ARGS` through the shell
// (ARGS is shell text: quote what needs it), stdout and stderr captured, exit status decoded
// (128 + the signal when a signal ended the run, as the shell reports it).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/app/file_text.hpp"

namespace halewing::test {

inline const std::string& halewing_binary() {
  static const std::string bin = std::string(HALEWING_BINARY_DIR) + "/bin/halewing";
  return bin;
}

struct RunResult {
  int status = -1;  // exit status, or 128 + signal
  std::string out;  // stdout
  std::string err;  // stderr
};

namespace detail {
// COMMAND through the shell, its stdout and stderr captured in CAPTURE.stdout / CAPTURE.stderr
// (default: a per-process file under the temporary directory), read back and left in place.
inline RunResult run_shell(const std::string& command, std::filesystem::path capture) {
  if (capture.empty())
    capture = std::filesystem::temp_directory_path() / ("halewing-test-run-" + std::to_string(::getpid()));
  const std::string o = capture.string() + ".stdout", e = capture.string() + ".stderr";
  const int s = std::system((command + " > '" + o + "' 2> '" + e + "'").c_str());
  RunResult r;
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

inline RunResult run_with_prefix(const std::string& prefix, const std::string& args, std::filesystem::path capture) {
  return run_shell(prefix + "'" + halewing_binary() + "' " + args, std::move(capture));
}
}  // namespace detail

// Runs in the current directory; the captured streams go to `capture` + ".stdout" / ".stderr"
// (default: a per-process file under the temporary directory), read back and left in place.
inline RunResult run_halewing(const std::string& args, std::filesystem::path capture = {}) {
  return detail::run_with_prefix("", args, std::move(capture));
}

// The same with `cwd` as the working directory (relative paths in ARGS and in the model resolve
// there); the captures stay outside it unless `capture` puts them there.
inline RunResult run_halewing_in(const std::filesystem::path& cwd, const std::string& args,
                                 std::filesystem::path capture = {}) {
  return detail::run_with_prefix("cd '" + cwd.string() + "' && ", args, std::move(capture));
}

// The exit status alone, for runs whose output the test does not read.
inline int halewing_status(const std::string& args, std::filesystem::path capture = {}) {
  return run_halewing(args, std::move(capture)).status;
}

// A fresh (removed, not created) path under the temporary directory, unique to the process.
inline std::filesystem::path scratch_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("halewing-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

// A fresh, empty directory under the temporary directory, unique to the process.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto p = scratch_path(name);
  std::filesystem::create_directories(p);
  return p;
}

// A fresh, empty directory under the build tree's test-output/ (kept after the run for inspection).
inline std::filesystem::path output_dir(const std::string& name) {
  const auto p = std::filesystem::path(HALEWING_BINARY_DIR) / "test-output" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace halewing::test

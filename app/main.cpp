// The halewing command: dispatches to the self-registered subcommands (app/cmd_*.cpp) and turns
// errors into the contract's exit statuses: 2 for bad input, 3 for internal failures, 128 + signal
// number for SIGINT/SIGTERM/SIGHUP (after removing every staged output; earlier results stay intact).
//
// Signals are not handled in a signal handler: they are blocked in every thread (threads that main
// starts inherit its mask), and one thread takes them with signalfd. The clean-up then runs as
// ordinary code, takes the output registry's lock (io/atomic_file.hpp) so that it cannot interleave
// with a commit's renames, and ends the process with _exit.
//
// Threads started before main() would not have that mask: OpenBLAS starts its pool in its library
// constructor. A signal the kernel delivered there took the default action and killed the process
// mid-write (leaving the staged directory), and during CHOLMOD's METIS ordering METIS's own SIGTERM
// handler longjmp'ed on the wrong thread (a segfault). So the signals are blocked in the executable's
// .preinit_array, which glibc's dynamic loader runs before any shared library's constructor: every
// thread a library starts while loading inherits the mask, whichever BLAS the system provides, and a
// signal that arrives before main() stays pending until the signalfd takes it. A handler that writes
// into a pipe (async-signal-safe) still catches what reaches a thread that unblocked the signals.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <new>
#include <streambuf>
#include <thread>

#include "modal/blas_threads.hpp"
#include "app/command.hpp"
#include "fem/errors.hpp"
#include "io/atomic_file.hpp"
#include "meshes/wing_builder.hpp"

namespace halewing::app {
namespace {
std::map<std::string, CommandSetup>& registry() {
  static std::map<std::string, CommandSetup> r;
  return r;
}
int g_exit_code = 0;

// Progress text that commands write to std::cerr is held back while the run is young, so that bad
// input found after a command has started talking (assembly finds a wrong section kind, --out is a
// file) still leaves exactly one line on stderr. Held text is released when the command succeeds,
// or as soon as the run has lasted kReleaseAfter: long runs still show their progress, and input
// errors are found well before that.
class HeldStderr : public std::streambuf {
 public:
  static constexpr std::chrono::seconds kReleaseAfter{5};
  void release() {
    std::lock_guard lock(mutex_);
    release_locked();
  }
  void discard() {
    std::lock_guard lock(mutex_);
    held_.clear();
  }

 protected:
  int_type overflow(int_type c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = char(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard lock(mutex_);
    if (!released_ && std::chrono::steady_clock::now() - start_ > kReleaseAfter) release_locked();
    if (released_)
      write_all(s, size_t(n));
    else
      held_.append(s, size_t(n));
    return n;
  }

 private:
  static void write_all(const char* s, size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(STDERR_FILENO, s, n);
      if (w <= 0) return;
      s += w;
      n -= size_t(w);
    }
  }
  void release_locked() {
    released_ = true;
    write_all(held_.data(), held_.size());
    held_.clear();
  }
  std::mutex mutex_;
  std::string held_;
  bool released_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};
HeldStderr& held_stderr() {
  static HeldStderr* h = new HeldStderr;  // never destroyed: streams may use it during exit
  return *h;
}

// One line on stderr, written with a single write() so that it cannot interleave with other output.
void error_line(const std::string& text) {
  held_stderr().discard();
  std::string s = "error: " + text;
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';  // the contract promises one line
  while (!s.empty() && s.back() == ' ') s.pop_back();
  s += '\n';
  std::fflush(stdout);
  std::cerr.flush();
  [[maybe_unused]] ssize_t n = ::write(STDERR_FILENO, s.data(), s.size());
}

// Signals that end the run. One that was ignored when halewing started (nohup, `cmd &` in a
// non-interactive shell) stays ignored.
sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&set, sig);
  }
  return set;
}

// Called by the dynamic loader before the shared libraries' constructors (ELF .preinit_array; the
// executable's own, so the tests' binaries, which do not link main.cpp, are unaffected).
void block_interrupts_before_libraries(int, char**, char**) {
  const sigset_t set = interrupt_signals();
  sigprocmask(SIG_BLOCK, &set, nullptr);
}
[[gnu::section(".preinit_array"), gnu::used]] void (*g_preinit)(int, char**,
                                                                char**) = block_interrupts_before_libraries;

int g_signal_pipe[2] = {-1, -1};

extern "C" void forward_signal(int sig) {
  const int saved = errno;
  const unsigned char b = static_cast<unsigned char>(sig);
  [[maybe_unused]] ssize_t n = ::write(g_signal_pipe[1], &b, 1);
  errno = saved;
}

// The clean-up thread: waits for a blocked signal (signalfd) or one a stray thread caught (pipe).
[[noreturn]] void wait_and_clean_up(int sfd) {
  int sig = 0;
  for (;;) {
    pollfd fds[2] = {{sfd, POLLIN, 0}, {g_signal_pipe[0], POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0) continue;  // EINTR
    signalfd_siginfo si{};
    unsigned char b = 0;
    if ((fds[0].revents & POLLIN) && ::read(sfd, &si, sizeof si) == ssize_t(sizeof si))
      sig = int(si.ssi_signo);
    else if ((fds[1].revents & POLLIN) && ::read(g_signal_pipe[0], &b, 1) == 1)
      sig = b;
    if (sig != 0) break;
  }
  io::remove_staged_outputs();
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  std::string s = std::string("halewing: interrupted by ") + name + "; no results were written\n";
  [[maybe_unused]] ssize_t n = ::write(STDERR_FILENO, s.data(), s.size());
  ::_exit(128 + sig);
}

void start_signal_thread() {
  static sigset_t set = interrupt_signals();
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;  // then the default action stays
  const int sfd = ::signalfd(-1, &set, SFD_CLOEXEC);
  if (sfd < 0 || ::pipe2(g_signal_pipe, O_CLOEXEC) != 0) {
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    return;
  }
  std::thread(wait_and_clean_up, sfd).detach();
  struct sigaction sa {};
  sa.sa_handler = forward_signal;
  sigfillset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP})
    if (sigismember(&set, sig)) sigaction(sig, &sa, nullptr);
}

// An exception that escapes a thread (an OpenMP region, a library callback) would call abort():
// report it like any other internal failure instead, and still leave no partial output.
[[noreturn]] void on_terminate() {
  std::string what = "unexpected termination";
  int code = 3;
  if (auto ep = std::current_exception()) {
    try {
      std::rethrow_exception(ep);
    } catch (const InputError& e) {
      what = e.what();
      code = 2;
    } catch (const std::bad_alloc&) {
      what = "out of memory: the model is too large for this machine";
    } catch (const std::exception& e) {
      what = std::string("internal: ") + e.what();
    } catch (...) {
      what = "internal: unknown exception";
    }
  }
  io::remove_staged_outputs();
  error_line(what);
  ::_exit(code);
}
}  // namespace

CommandRegistrar::CommandRegistrar(const std::string& name, CommandSetup setup) { registry()[name] = std::move(setup); }
void set_exit_code(int code) { g_exit_code = code; }

}  // namespace halewing::app

int main(int argc, char** argv) {
  using namespace halewing;
  std::set_terminate(app::on_terminate);
  app::start_signal_thread();
  std::cerr.rdbuf(&app::held_stderr());
  std::clog.rdbuf(&app::held_stderr());
  // Gmsh's own log of the wing mesher, switched here: the library reads no environment (#15).
  if (std::getenv("HALEWING_GMSH_VERBOSE")) {
    meshes::WingMeshSettings s = meshes::wing_mesh_settings();
    s.verbose = true;
    meshes::set_wing_mesh_settings(s);
  }
  // Exceptions thrown in a command's CLI11 callback propagate out of app.parse() and land here too.
  try {
    CLI::App app{"halewing: flexible HALE wing from geometry to flutter"};
    app.set_version_flag("--version", std::string("halewing ") + HALEWING_VERSION + "\nBLAS (dgemm_): " +
                                          modal::blas_library());
    app.require_subcommand(1);
    for (auto& [name, setup] : app::registry()) setup(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      app::held_stderr().release();
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      app::held_stderr().release();
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      app::held_stderr().release();
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      app::error_line(std::string(e.what()) + " (see halewing --help)");
      return 2;
    }
  } catch (const InputError& e) {
    app::error_line(e.what());
    return 2;
  } catch (const SolverError& e) {
    app::error_line(std::string("solver: ") + e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    app::error_line("out of memory: the model is too large for this machine (coarsen the mesh or ask for fewer modes)");
    return 3;
  } catch (const std::filesystem::filesystem_error& e) {
    // Filesystem trouble is almost always the output path (permissions, a full disk).
    app::error_line(e.path1().string() + ": " + e.code().message());
    return 2;
  } catch (const std::exception& e) {
    app::error_line(std::string("internal: ") + e.what());
    return 3;
  } catch (...) {
    app::error_line("internal: unknown exception");
    return 3;
  }
  app::held_stderr().release();
  return app::g_exit_code;
}

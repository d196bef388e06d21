// Child processes of dnmpc-launch and of the multi-process tests: started with fork + exec in
// their own process group (a terminal's Ctrl-C reaches the launcher alone, which forwards it),
// told to terminate (SIGTERM) if their parent dies, and signalled only by their own PID.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace dnmpc {

struct ChildSpec {
  std::string name;               // for messages, e.g. "agent 3"
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::string output_path;        // stdout (and stderr unless keep_stderr) go here; empty:
                                  // inherited
  bool keep_stderr = false;       // stderr stays the parent's (progress lines)
  // "NAME=value" entries set in the child's environment on top of the parent's (e.g.
  // FASTRTPS_DEFAULT_PROFILES_FILE=...); an entry replaces the parent's variable of that name.
  std::vector<std::string> environment;
};

class ChildProcess {
 public:
  // Throws std::runtime_error when the process cannot be created (the exec itself failing
  // shows as exit code 127).
  explicit ChildProcess(ChildSpec spec);
  ~ChildProcess();  // a child still running is killed (SIGKILL) and reaped
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return spec_.name; }
  pid_t pid() const { return pid_; }
  // Reaps the child if it has ended (never blocks).
  bool running();
  // Polls until the child ended or the timeout passed; true when it ended.
  bool waitFor(std::chrono::milliseconds timeout);
  // Sends a signal if the child still runs.
  void signal(int signal_number);
  // The exit code, or 128 + the signal that ended it; empty while running.
  std::optional<int> exitCode() const { return exit_code_; }
  bool killedBySignal() const { return signal_ != 0; }
  // "exit 0", "exit 3", "killed by signal 9 (Killed)", "running".
  std::string statusText() const;

 private:
  ChildSpec spec_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  int signal_ = 0;
};

// Runs argv (no shell) to its end, stdout and stderr into *output (through a temporary file);
// returns ChildProcess::exitCode (127: argv[0] could not be executed). Throws
// std::invalid_argument for an empty argv, std::runtime_error when no process can be made.
int runToCompletion(const std::vector<std::string>& argv, std::string* output);

// The directory of the running executable (/proc/self/exe), to find the sibling programs.
std::string executableDirectory();

// The last `lines` lines of a text file (empty if unreadable).
std::string tailOfFile(const std::string& path, int lines);

}  // namespace dnmpc

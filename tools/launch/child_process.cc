#include "tools/launch/child_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace dnmpc {

ChildProcess::ChildProcess(ChildSpec spec) : spec_(std::move(spec)) {
  if (spec_.argv.empty()) throw std::invalid_argument("child '" + spec_.name + "' has no argv");
  // Everything the child needs is prepared before fork: after it only async-signal-safe calls.
  std::vector<char*> argv;
  for (std::string& argument : spec_.argv) argv.push_back(argument.data());
  argv.push_back(nullptr);
  // The environment: the parent's, each name of spec_.environment replaced or added.
  std::vector<std::string> environment = spec_.environment;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string variable(*entry);
    const std::string name = variable.substr(0, variable.find('='));
    bool replaced = false;
    for (const std::string& own : spec_.environment) {
      replaced = replaced || own.compare(0, name.size() + 1, name + "=") == 0;
    }
    if (!replaced) environment.push_back(variable);
  }
  std::vector<char*> envp;
  for (std::string& variable : environment) envp.push_back(variable.data());
  envp.push_back(nullptr);
  int output_fd = -1;
  if (!spec_.output_path.empty()) {
    output_fd = ::open(spec_.output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (output_fd < 0) {
      throw std::runtime_error("cannot write '" + spec_.output_path + "' for " + spec_.name + ": " +
                               std::strerror(errno));
    }
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    const int error = errno;
    if (output_fd >= 0) ::close(output_fd);
    throw std::runtime_error("cannot start " + spec_.name + ": " + std::strerror(error));
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);  // the parent died before prctl
    if (output_fd >= 0) {
      ::dup2(output_fd, STDOUT_FILENO);
      if (!spec_.keep_stderr) ::dup2(output_fd, STDERR_FILENO);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  if (output_fd >= 0) ::close(output_fd);
}

ChildProcess::~ChildProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

bool ChildProcess::running() {
  if (exit_code_) return false;
  int status = 0;
  const pid_t result = ::waitpid(pid_, &status, WNOHANG);
  if (result == 0) return true;
  if (result == pid_) {
    if (WIFEXITED(status)) {
      exit_code_ = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      signal_ = WTERMSIG(status);
      exit_code_ = 128 + signal_;
    } else {
      return true;  // stopped or continued: still there
    }
    return false;
  }
  exit_code_ = 255;  // not our child any more (cannot happen unless reaped elsewhere)
  return false;
}

bool ChildProcess::waitFor(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

void ChildProcess::signal(int signal_number) {
  if (running()) ::kill(pid_, signal_number);
}

std::string ChildProcess::statusText() const {
  if (!exit_code_) return "running";
  if (signal_ != 0) {
    return "killed by signal " + std::to_string(signal_) + " (" + ::strsignal(signal_) + ")";
  }
  return "exit " + std::to_string(*exit_code_);
}

int runToCompletion(const std::vector<std::string>& argv, std::string* output) {
  if (argv.empty()) throw std::invalid_argument("runToCompletion: no program given");
  static std::atomic<int> counter{0};
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("dnmpc_child_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".log"))
          .string();
  int code = -1;
  {
    ChildProcess child(ChildSpec{argv[0], argv, path, false, {}});
    while (!child.waitFor(std::chrono::hours(1))) {
    }
    code = child.exitCode().value_or(-1);
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  output->append(text.str());
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return code;
}

std::string executableDirectory() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot read /proc/self/exe: " + error.message());
  return self.parent_path().string();
}

std::string tailOfFile(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string text;
  for (const std::string& line : last) text += line + "\n";
  return text;
}

}  // namespace dnmpc

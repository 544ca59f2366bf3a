#include "tests/support/server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "absl/strings/str_cat.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

pid_t Spawn(const std::string& binary, const std::vector<std::string>& args, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(fd, STDOUT_FILENO);
  dup2(fd, STDERR_FILENO);
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(binary.c_str(), argv.data());
  _exit(127);
}

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string UniqueLogPath(const std::string& stem) {
  static int counter = 0;
  return absl::StrCat(std::filesystem::temp_directory_path().string(), "/", stem, "-", getpid(), "-",
                      ++counter, ".log");
}

}  // namespace

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Start(const std::string& data_dir,
                                                                    const std::vector<std::string>& extra_args) {
  const std::string log = UniqueLogPath("semap-server");
  const std::string ready = log + ".ready";
  std::filesystem::remove(ready);
  std::vector<std::string> args{"--data-dir", data_dir, "--listen", "127.0.0.1:0", "--ready-file", ready};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const pid_t pid = Spawn(SEMAP_SERVER_BINARY, args, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(ready)) {
      std::string address = ReadFileBytes(ready);
      while (!address.empty() && (address.back() == '\n')) address.pop_back();
      return std::unique_ptr<ServerProcess>(new ServerProcess(pid, address, log));
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return absl::InternalError(absl::StrCat("semap-server exited with ", ExitCode(status), ": ",
                                              ReadFileBytes(log)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::DeadlineExceededError("semap-server did not become ready within 20 s: " + ReadFileBytes(log));
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) Stop(SIGKILL);
  std::filesystem::remove(log_);
  std::filesystem::remove(log_ + ".ready");
}

int ServerProcess::Stop(int signal) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = 0;
  return ExitCode(status);
}

std::string ServerProcess::Output() const { return ReadFileBytes(log_); }

std::pair<int, std::string> RunProgram(const std::string& binary, const std::vector<std::string>& args) {
  const std::string log = UniqueLogPath("semap-run");
  const pid_t pid = Spawn(binary, args, log);
  int status = 0;
  waitpid(pid, &status, 0);
  std::string output = ReadFileBytes(log);
  std::filesystem::remove(log);
  return {ExitCode(status), output};
}

BackgroundProgram::BackgroundProgram(const std::string& binary, const std::vector<std::string>& args)
    : log_(UniqueLogPath("semap-background")) {
  pid_ = Spawn(binary, args, log_);
}

BackgroundProgram::~BackgroundProgram() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::filesystem::remove(log_);
}

std::pair<int, std::string> BackgroundProgram::Wait() {
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = 0;
  return {ExitCode(status), ReadFileBytes(log_)};
}

std::pair<int, std::string> RunServerToExit(const std::vector<std::string>& args) {
  return RunProgram(SEMAP_SERVER_BINARY, args);
}

}  // namespace semap::testing

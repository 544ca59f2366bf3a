#include "eval/server_child.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"

extern char** environ;

namespace semap::eval {
namespace {

constexpr auto kStartTimeout = std::chrono::seconds(20);

std::string BesideThisProgram() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return (self.parent_path().parent_path() / "server" / "semap-server").string();
}

}  // namespace

absl::StatusOr<std::unique_ptr<ServerChild>> ServerChild::Start(std::string binary, const std::string& folder) {
  if (binary.empty()) binary = BesideThisProgram();
  if (!std::filesystem::exists(binary)) {
    return absl::NotFoundError(absl::StrCat("no semap-server at ", binary, "; pass --server HOST:PORT or --server-binary"));
  }
  std::filesystem::create_directories(folder);
  const std::string ready = folder + "/server.address", log = folder + "/server.log";
  std::filesystem::remove(ready);
  // Refined only when the evaluation asks (--refine), so that a slow machine's idle time
  // changes nothing.
  std::vector<std::string> args{binary,         "--data-dir", folder + "/live-data", "--listen", "127.0.0.1:0",
                                "--ready-file", ready,        "--refine-idle",       "0",
                                // Frames stream faster than real time: every camera frame is
                                // described, none dropped for a busy worker.
                                "--rgbd-when-busy", "wait"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, binary.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return absl::InternalError(absl::StrCat("cannot start ", binary));
  const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(ready);
    std::string address;
    if (in >> address) return std::unique_ptr<ServerChild>(new ServerChild(pid, address));
    if (waitpid(pid, nullptr, WNOHANG) == pid) {
      return absl::InternalError(absl::StrCat("semap-server exited at start; see ", log));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::DeadlineExceededError(absl::StrCat("semap-server did not start within 20 s; see ", log));
}

ServerChild::~ServerChild() {
  kill(pid_, SIGTERM);
  waitpid(pid_, nullptr, 0);
}

}  // namespace semap::eval

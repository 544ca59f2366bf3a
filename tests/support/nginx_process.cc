#include "tests/support/nginx_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

bool Accepts(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool connected = connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  close(fd);
  return connected;
}

// nginx's own configuration around the test's: everything it writes stays in `prefix`.
std::string MainConfig(const std::string& prefix) {
  std::string config = absl::StrCat("daemon off;\nmaster_process on;\nworker_processes 1;\npid ", prefix,
                                    "/nginx.pid;\nerror_log ", prefix, "/error.log info;\n");
  // As root, workers would run as nobody, who cannot enter the test's private directory.
  if (geteuid() == 0) config += "user root;\n";
  absl::StrAppend(&config, "events { worker_connections 1024; }\nhttp {\n  access_log off;\n");
  for (const char* temp : {"client_body", "proxy", "fastcgi", "uwsgi", "scgi"}) {
    absl::StrAppend(&config, "  ", temp, "_temp_path ", prefix, "/temp-", temp, ";\n");
  }
  absl::StrAppend(&config, "  include ", prefix, "/semap.conf;\n}\n");
  return config;
}

}  // namespace

int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t length = sizeof(address);
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(fd);
  return ntohs(address.sin_port);
}

absl::StatusOr<std::unique_ptr<NginxProcess>> NginxProcess::Start(const std::string& prefix,
                                                                  const std::string& http_config, int port) {
  if (!std::filesystem::exists(kBinary)) {
    return absl::FailedPreconditionError(absl::StrCat(kBinary, " is missing: scripts/setup installs Debian's nginx"));
  }
  std::filesystem::create_directories(prefix);
  WriteFileBytes(prefix + "/semap.conf", http_config);
  WriteFileBytes(prefix + "/nginx.conf", MainConfig(prefix));
  const std::string log = prefix + "/stdout.log";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const std::string config = prefix + "/nginx.conf", errors = prefix + "/error.log";
    execl(kBinary, kBinary, "-p", prefix.c_str(), "-c", config.c_str(), "-e", errors.c_str(), nullptr);
    _exit(127);
  }
  std::unique_ptr<NginxProcess> nginx(new NginxProcess(pid, prefix));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    if (Accepts(port)) return nginx;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      nginx->pid_ = 0;
      return absl::InternalError(absl::StrCat("nginx exited: ", ReadFileBytes(log), nginx->ErrorLog()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return absl::DeadlineExceededError(absl::StrCat("nginx did not listen on ", port, " within 10 s: ", nginx->ErrorLog()));
}

NginxProcess::~NginxProcess() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  waitpid(pid_, nullptr, 0);
}

std::string NginxProcess::ErrorLog() const {
  return std::filesystem::exists(prefix_ + "/error.log") ? ReadFileBytes(prefix_ + "/error.log") : "";
}

}  // namespace semap::testing

#ifndef SEMAP_TESTS_SUPPORT_SERVER_PROCESS_H_
#define SEMAP_TESTS_SUPPORT_SERVER_PROCESS_H_

#include <sys/types.h>

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace semap::testing {

// A real semap-server child process on a loopback port the OS picks.
class ServerProcess {
 public:
  // Starts the server on the data directory `data_dir` and waits until it serves (or
  // fails to start).
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(const std::string& data_dir,
                                                              const std::vector<std::string>& extra_args = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& address() const { return address_; }
  // Sends `signal` and waits for the exit; returns the exit code (128 + n if killed).
  int Stop(int signal);
  // What the server wrote to stdout and stderr so far.
  std::string Output() const;

 private:
  ServerProcess(pid_t pid, std::string address, std::string log) : pid_(pid), address_(std::move(address)), log_(std::move(log)) {}
  pid_t pid_;
  std::string address_;
  std::string log_;
};

// Runs the server binary to completion with the given arguments (for start-up errors):
// returns the exit code and the combined output.
std::pair<int, std::string> RunServerToExit(const std::vector<std::string>& args);

// A program running in the background, its output collected.
class BackgroundProgram {
 public:
  BackgroundProgram(const std::string& binary, const std::vector<std::string>& args);
  ~BackgroundProgram();
  BackgroundProgram(const BackgroundProgram&) = delete;
  BackgroundProgram& operator=(const BackgroundProgram&) = delete;
  // Waits for the exit: exit code and combined output.
  std::pair<int, std::string> Wait();

 private:
  pid_t pid_;
  std::string log_;
};

// Runs any binary to completion: exit code and combined output.
std::pair<int, std::string> RunProgram(const std::string& binary, const std::vector<std::string>& args);

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_SERVER_PROCESS_H_

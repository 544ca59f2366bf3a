#ifndef SEMAP_EVAL_SERVER_CHILD_H_
#define SEMAP_EVAL_SERVER_CHILD_H_

#include <sys/types.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace semap::eval {

// A semap-server that semap-eval starts for an experiment that needs one: on a fresh
// database in a folder of its own, on a loopback port the OS picks; stopped (SIGTERM) when
// destroyed.
class ServerChild {
 public:
  // `binary` empty: the semap-server built beside this program.
  static absl::StatusOr<std::unique_ptr<ServerChild>> Start(std::string binary, const std::string& folder);
  ~ServerChild();
  ServerChild(const ServerChild&) = delete;
  ServerChild& operator=(const ServerChild&) = delete;
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }

 private:
  ServerChild(pid_t pid, std::string address) : pid_(pid), address_(std::move(address)) {}
  pid_t pid_;
  std::string address_;
};

}  // namespace semap::eval

#endif  // SEMAP_EVAL_SERVER_CHILD_H_

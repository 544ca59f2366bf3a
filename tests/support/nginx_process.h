#ifndef SEMAP_TESTS_SUPPORT_NGINX_PROCESS_H_
#define SEMAP_TESTS_SUPPORT_NGINX_PROCESS_H_

#include <sys/types.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace semap::testing {

// Debian's nginx, run in the foreground under a test's own prefix directory, with
// `http_config` (what /etc/nginx/conf.d/ would hold) read inside its http block. Stopped
// at destruction with SIGTERM, which its master passes on to its workers.
class NginxProcess {
 public:
  static constexpr char kBinary[] = "/usr/sbin/nginx";

  // Starts nginx and waits until it accepts connections on 127.0.0.1:`port`.
  static absl::StatusOr<std::unique_ptr<NginxProcess>> Start(const std::string& prefix, const std::string& http_config,
                                                             int port);
  ~NginxProcess();
  NginxProcess(const NginxProcess&) = delete;
  NginxProcess& operator=(const NginxProcess&) = delete;

  std::string ErrorLog() const;

 private:
  NginxProcess(pid_t pid, std::string prefix) : pid_(pid), prefix_(std::move(prefix)) {}
  pid_t pid_;
  std::string prefix_;
};

// A TCP port on 127.0.0.1 that was free a moment ago.
int FreeLoopbackPort();

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_NGINX_PROCESS_H_

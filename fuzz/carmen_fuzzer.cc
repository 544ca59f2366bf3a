// Any text as a CARMEN log: every line parsed as semap-agent replay parses it.

#include <cstddef>
#include <cstdint>

#include "robot-agent/replay/carmen_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  semap::replay::ParseCarmenText(text, "fuzz.log").IgnoreError();
  return 0;
}

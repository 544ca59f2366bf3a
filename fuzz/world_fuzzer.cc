// Any text as a simulator world file (JSON of robot-agent/sim/world_file.proto).

#include <cstddef>
#include <cstdint>
#include <string>

#include "robot-agent/sim/world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  semap::sim::ParseWorld(json, "fuzz", "fuzz.json").IgnoreError();
  return 0;
}

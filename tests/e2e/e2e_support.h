#ifndef SEMAP_TESTS_E2E_E2E_SUPPORT_H_
#define SEMAP_TESTS_E2E_E2E_SUPPORT_H_

#include <vector>

#include "client/semap_client.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/room_scenario.h"

namespace semap::testing {

// The frames of a simulated 6 x 4 m room tour, on the wire.
inline std::vector<v1::SensorFrame> RoomWireFrames(int n, const std::string& site,
                                                   const std::string& session = "tour") {
  sim::RoomScenario room;
  room.frames = n;
  std::vector<v1::SensorFrame> wire;
  for (const SensorFrame& frame : sim::RoomFrames(room, site, session)) wire.push_back(agent::ToProto(frame));
  return wire;
}

// Streams the frames on one call and returns every event in order with the summary;
// `answers` are only the FrameAccepted / FrameRejected events, one per frame.
struct Exchange {
  std::vector<v1::PerceptionEvent> events;
  std::vector<v1::PerceptionEvent> answers;
  client::StreamSummary summary;
};

inline Exchange StreamAll(client::SemapClient& client, const std::vector<v1::SensorFrame>& frames) {
  Exchange exchange;
  std::size_t next = 0;
  exchange.summary = client::StreamFrames(
      *client.channel(),
      [&]() -> std::optional<v1::SensorFrame> {
        if (next >= frames.size()) return std::nullopt;
        return frames[next++];
      },
      [&](const v1::PerceptionEvent& event) {
        exchange.events.push_back(event);
        if (event.has_frame_accepted() || event.has_frame_rejected()) exchange.answers.push_back(event);
      });
  return exchange;
}

}  // namespace semap::testing

#endif  // SEMAP_TESTS_E2E_E2E_SUPPORT_H_

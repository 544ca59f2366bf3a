#ifndef SEMAP_TESTS_SUPPORT_TABLE_TOP_CAMERA_H_
#define SEMAP_TESTS_SUPPORT_TABLE_TOP_CAMERA_H_

#include "robot-agent/sim/scenario.h"

namespace semap::testing {

// The simulated robot's camera as the camera-track tests mount it: 1.2 m up and tilted
// 25 degrees down, so that table tops are in view (from 0.9 m a top 2 m away is a few
// rows of pixels); 2 frames a second of 160 x 120, since the segmentation keeps 160
// pixels a row at any size.
inline void UseTableTopCamera(sim::ScenarioOptions& options) {
  options.rgbd_rate_hz = 2.0;
  options.camera.width = 160;
  options.camera.height = 120;
  options.camera.mount_z_m = 1.2;
  options.camera.tilt_down_deg = 25.0;
}

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_TABLE_TOP_CAMERA_H_

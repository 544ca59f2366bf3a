#ifndef SEMAP_CORE_PIPELINE_RGBD_WORKER_H_
#define SEMAP_CORE_PIPELINE_RGBD_WORKER_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/geometry/pose2.h"
#include "core/rgbd/rgbd_views.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// Segments and describes RGB-D frames off the laser's path. A 640 x 480 frame costs about
// 25 ms (bench/rgbd), as much as a 40 Hz laser leaves between scans, so with `threaded` a
// thread of its own does it and the site's frames never wait for the camera; without,
// Submit does the work at once (tests, and replays that want the same result each time).
// A frame that finds `max_pending` frames queued is dropped: a camera too fast for the
// machine loses frames, not laser scans.
class RgbdWorker {
 public:
  struct Options {
    bool threaded = true;
    std::size_t max_pending = 2;
    RgbdViewExtractor::Options extractor;
  };

  // Which camera frame, and where its robot stood.
  struct Stamp {
    std::string session_id;
    uint64_t sequence = 0;
    double time = 0.0;
    Pose2 map_from_robot;
  };
  struct Job {
    Stamp stamp;
    RgbdImage image;
  };
  struct Done {
    Stamp stamp;
    std::vector<DescribedRgbdView> views;
  };

  explicit RgbdWorker(const Options& options);
  ~RgbdWorker();
  RgbdWorker(const RgbdWorker&) = delete;
  RgbdWorker& operator=(const RgbdWorker&) = delete;

  // Queues a frame; false (and the frame dropped) when max_pending are waiting.
  bool Submit(Job job);
  // The frames described since the last call, in the order they were submitted.
  std::vector<Done> TakeDone();
  // Waits until every submitted frame is described (the end of a stream).
  void WaitIdle();
  uint64_t dropped() const;

 private:
  void Run();
  Done Describe(Job job) const;

  const Options options_;
  const RgbdViewExtractor extractor_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Job> pending_;
  std::vector<Done> done_;
  bool busy_ = false;
  bool stopping_ = false;
  uint64_t dropped_ = 0;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_RGBD_WORKER_H_

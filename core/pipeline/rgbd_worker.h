#ifndef SEMAP_CORE_PIPELINE_RGBD_WORKER_H_
#define SEMAP_CORE_PIPELINE_RGBD_WORKER_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/concurrency/work_pool.h"
#include "core/geometry/pose2.h"
#include "core/rgbd/rgbd_views.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// Segments and describes RGB-D frames off the laser's path. A 640 x 480 frame costs about
// 25 ms (bench/rgbd), as much as a 40 Hz laser leaves between scans, so with a `pool` the
// pool's threads do it (the server's one pool, shared by every site, rather than a thread
// per site) and a site's frame does not wait for its camera frames (only a stream's end
// does, WaitIdle); without, Submit does the work at once (tests, and replays that want the same result each time). A frame that
// finds `max_pending` frames queued is dropped: a camera too fast for the machine loses
// frames, not laser scans.
class RgbdWorker {
 public:
  struct Options {
    WorkPool* pool = nullptr;  // not owned; must outlive the worker's last Submit
    std::size_t max_pending = 2;
    // True: a frame that finds max_pending queued is described on the caller's thread (its
    // site's stream slows) rather than dropped, for replays and evaluations that stream
    // faster than real time and must see every frame (semap-server --rgbd-when-busy wait).
    bool describe_when_full = false;
    RgbdViewExtractor::Options extractor;
  };

  // Which camera frame, and where its robot stood.
  struct Stamp {
    std::string session_id;
    uint64_t sequence = 0;
    double time = 0.0;
    Pose2 map_from_robot;
    // The frame had a laser scan: the things on the floor it shows have laser tracks.
    bool with_laser = true;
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

  // Queues a frame; false (and the frame dropped) when max_pending are waiting, unless
  // describe_when_full (then it is described at once, as Describe does).
  bool Submit(Job job);
  // Describes a frame on the calling thread, after those queued before it, never dropping
  // it: for a frame whose camera image is all it brings (no laser scan), whose stream is
  // then slowed rather than its image lost.
  void Describe(Job job);
  // The frames described since the last call, in the order they were submitted.
  std::vector<Done> TakeDone();
  // Until every submitted frame is described (the end of a stream): describes the queued
  // ones itself, so that waiting on a pool thread cannot wait for that pool.
  void WaitIdle();
  uint64_t dropped() const;

 private:
  // What the pool's task shares with the worker: the task may run after the worker is
  // gone, and then finds `stopping` and does nothing.
  struct Shared {
    explicit Shared(const RgbdViewExtractor::Options& options) : extractor(options) {}
    const RgbdViewExtractor extractor;
    std::mutex mutex;
    std::condition_variable idle;
    std::deque<Job> pending;
    std::vector<Done> done;
    bool describing = false;  // one frame at a time, so that they are done in order
    bool scheduled = false;   // a task of the pool's will take `pending`
    bool stopping = false;
    uint64_t dropped = 0;
  };
  // Describes queued frames until none is left (or the worker is going).
  static void DescribePending(Shared& shared, std::unique_lock<std::mutex>& lock);
  // Queues `job` and describes the queue on the calling thread (`lock` held on entry).
  void DescribeHere(Job job, std::unique_lock<std::mutex>& lock);

  const Options options_;
  const std::shared_ptr<Shared> shared_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_RGBD_WORKER_H_

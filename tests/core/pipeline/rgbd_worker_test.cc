// The RGB-D worker: frames described on a shared pool, in order; a full queue drops
// frames rather than making the caller wait, unless the caller describes them itself.

#include "core/pipeline/rgbd_worker.h"

#include <chrono>
#include <future>
#include <random>

#include <gtest/gtest.h>

#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/world.h"

namespace semap {
namespace {

RgbdImage LabFrame() {
  absl::StatusOr<sim::World> lab = sim::LoadWorld("lab");
  EXPECT_TRUE(lab.ok()) << lab.status();
  lab->furniture.clear();
  lab->AddObject(*sim::FindType("box_large"), {4.0, 4.0, 0.0});
  const sim::Scene scene(*lab, 0.0);
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  sim::CameraModel camera;
  camera.width = 320;
  camera.height = 240;
  return sim::SimulateCamera(scene, Pose2{2.0, 4.0, 0.0}, camera, 1.0, rng, &ids);
}

RgbdWorker::Job JobOf(const RgbdImage& image, uint64_t sequence) {
  return {{"s", sequence, 0.1 * static_cast<double>(sequence), Pose2{}}, image};
}

TEST(RgbdWorker, WithoutAPoolEachFrameIsDescribedAtOnce) {
  RgbdWorker worker(RgbdWorker::Options{});
  const RgbdImage image = LabFrame();
  for (uint64_t s = 1; s <= 3; ++s) EXPECT_TRUE(worker.Submit(JobOf(image, s)));
  const std::vector<RgbdWorker::Done> done = worker.TakeDone();
  ASSERT_EQ(done.size(), 3u);
  for (std::size_t i = 0; i < done.size(); ++i) {
    EXPECT_EQ(done[i].stamp.sequence, i + 1);
    ASSERT_EQ(done[i].views.size(), 1u);  // the box
    EXPECT_EQ(done[i].views[0].descriptors.size(), 3u);  // surflet, TBGR, colour
  }
  EXPECT_TRUE(worker.TakeDone().empty());
  EXPECT_EQ(worker.dropped(), 0u);
}

// Ten frames at once: the two the queue holds (and the one in hand) are described, in
// order; the rest are dropped and counted. Submit never waits for a description.
TEST(RgbdWorker, AFullQueueDropsFramesAndTheRestComeInOrder) {
  WorkPool pool(2);
  RgbdWorker::Options options;
  options.pool = &pool;
  RgbdWorker worker(options);
  const RgbdImage image = LabFrame();
  int accepted = 0;
  for (uint64_t s = 1; s <= 10; ++s) accepted += worker.Submit(JobOf(image, s));
  worker.WaitIdle();
  const std::vector<RgbdWorker::Done> done = worker.TakeDone();
  EXPECT_EQ(static_cast<int>(done.size()), accepted);
  EXPECT_EQ(worker.dropped() + done.size(), 10u);
  EXPECT_GE(worker.dropped(), 1u);  // a description takes milliseconds, ten submits microseconds
  for (std::size_t i = 1; i < done.size(); ++i) EXPECT_LT(done[i - 1].stamp.sequence, done[i].stamp.sequence);
}

// Asked to describe rather than drop (a replay faster than real time), a full queue makes
// the caller describe: every frame is described, in order.
TEST(RgbdWorker, AFullQueueMadeToWaitDescribesEveryFrameInOrder) {
  WorkPool pool(2);
  RgbdWorker::Options options;
  options.pool = &pool;
  options.describe_when_full = true;
  RgbdWorker worker(options);
  const RgbdImage image = LabFrame();
  for (uint64_t s = 1; s <= 10; ++s) EXPECT_TRUE(worker.Submit(JobOf(image, s)));
  worker.WaitIdle();
  const std::vector<RgbdWorker::Done> done = worker.TakeDone();
  ASSERT_EQ(done.size(), 10u);
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i].stamp.sequence, i + 1);
  EXPECT_EQ(worker.dropped(), 0u);
}

// A camera-only robot's frames are described by the caller, never dropped, after those
// queued before them and in order with them, however fast they come.
TEST(RgbdWorker, AFrameDescribedByTheCallerIsNeverDroppedAndKeepsItsPlace) {
  WorkPool pool(2);
  RgbdWorker::Options options;
  options.pool = &pool;
  RgbdWorker worker(options);
  const RgbdImage image = LabFrame();
  int queued = 0;
  for (uint64_t s = 1; s <= 10; ++s) {
    if (s % 2 == 1) {
      queued += worker.Submit(JobOf(image, s));
    } else {
      worker.Describe(JobOf(image, s));
    }
  }
  worker.WaitIdle();
  const std::vector<RgbdWorker::Done> done = worker.TakeDone();
  EXPECT_EQ(static_cast<int>(done.size()), queued + 5);
  std::vector<uint64_t> described;
  for (const RgbdWorker::Done& d : done) {
    if (d.stamp.sequence % 2 == 0) described.push_back(d.stamp.sequence);
  }
  EXPECT_EQ(described, (std::vector<uint64_t>{2, 4, 6, 8, 10}));
  for (std::size_t i = 1; i < done.size(); ++i) EXPECT_LT(done[i - 1].stamp.sequence, done[i].stamp.sequence);
}

// Waiting for the camera on the pool's only thread must not wait for that thread: the
// waiter describes what is queued itself.
TEST(RgbdWorker, WaitingOnThePoolsOwnThreadDescribesTheQueueItself) {
  WorkPool pool(1);
  RgbdWorker::Options options;
  options.pool = &pool;
  RgbdWorker worker(options);
  const RgbdImage image = LabFrame();
  std::promise<std::size_t> described;
  pool.Post([&] {
    EXPECT_TRUE(worker.Submit(JobOf(image, 1)));  // its pool task queues behind this one
    worker.WaitIdle();
    described.set_value(worker.TakeDone().size());
  });
  std::future<std::size_t> result = described.get_future();
  ASSERT_EQ(result.wait_for(std::chrono::seconds(60)), std::future_status::ready);
  EXPECT_EQ(result.get(), 1u);
}

// Sites are released with camera frames still queued: the worker goes at once and the
// pool's later task for it does nothing.
TEST(RgbdWorker, AWorkerDestroyedWithFramesQueuedLeavesThePoolWorking) {
  WorkPool pool(1);
  std::promise<void> release;
  pool.Post([future = release.get_future().share()] { future.wait(); });  // holds the pool's thread
  const RgbdImage image = LabFrame();
  {
    RgbdWorker::Options options;
    options.pool = &pool;
    RgbdWorker worker(options);
    EXPECT_TRUE(worker.Submit(JobOf(image, 1)));
  }
  release.set_value();
  std::promise<void> ran;
  pool.Post([&] { ran.set_value(); });
  EXPECT_EQ(ran.get_future().wait_for(std::chrono::seconds(60)), std::future_status::ready);
}

}  // namespace
}  // namespace semap

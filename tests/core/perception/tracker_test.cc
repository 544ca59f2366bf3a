// The tracker (thesis 3.4.5): starts, ends, and the limits that keep a track bounded.

#include "core/perception/tracker.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

Detection At(double x, double y) { return Detection{DetectionSource::kSegmentation, {{x, y}}, {x, y}}; }

TEST(Tracker, ReportsStartsAndEndsWithTheirViews) {
  Tracker tracker(Tracker::Options{});
  // A still box and a person walking 1 m/s past it, 40 frames a second for 2 s.
  uint64_t box = 0, person = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k / 40.0;
    const Tracker::Update u = tracker.Process({At(2.0, 0.0), At(-1.0 + t, 1.0)}, {}, t, k + 1);
    if (k == 0) {
      ASSERT_EQ(u.started.size(), 2u);
      box = u.assigned[0];
      person = u.assigned[1];
    } else {
      EXPECT_TRUE(u.started.empty());
      EXPECT_EQ(u.assigned[0], box);
      EXPECT_EQ(u.assigned[1], person);
    }
  }
  // Both leave; 2 s later the tracks end with all their views.
  const Tracker::Update later = tracker.Process({}, {}, 2.0 + 2.1, 81);
  ASSERT_EQ(later.ended.size(), 2u);
  EXPECT_EQ(later.ended[0].views.size(), 80u);
  EXPECT_TRUE(tracker.live().empty());
  // A detection far from every live track starts a new one.
  const Tracker::Update again = tracker.Process({At(2.0, 0.0)}, {}, 4.2, 82);
  EXPECT_EQ(again.started.size(), 1u);
  EXPECT_NE(again.assigned[0], box);
}

TEST(Tracker, ATrackEndsAfterItsTimeoutInFramesWhenTheRobotsClockStandsStill) {
  Tracker::Options options;
  options.timeout_frames = 50;
  Tracker tracker(options);
  ASSERT_EQ(tracker.Process({At(1.0, 0.0)}, {}, 10.0, 1).started.size(), 1u);
  // The clock is frozen at 10 s: the seconds never run out, the frames do.
  for (uint64_t seq = 2; seq <= 51; ++seq) EXPECT_TRUE(tracker.Process({}, {}, 10.0, seq).ended.empty()) << seq;
  const Tracker::Update over = tracker.Process({}, {}, 10.0, 52);
  ASSERT_EQ(over.ended.size(), 1u);
  EXPECT_EQ(over.ended[0].views.size(), 1u);
  EXPECT_TRUE(tracker.live().empty());
}

TEST(Tracker, AFullTrackEndsAndTheThingStillSeenStartsANewOne) {
  Tracker::Options options;
  options.max_views = 100;
  Tracker tracker(options);
  uint64_t first = 0;
  for (int k = 0; k < 100; ++k) {
    const Tracker::Update u = tracker.Process({At(1.0, 0.0)}, {}, k / 40.0, k + 1);
    EXPECT_TRUE(u.ended.empty());
    if (k == 0) first = u.assigned[0];
  }
  const Tracker::Update next = tracker.Process({At(1.0, 0.0)}, {}, 100 / 40.0, 101);
  ASSERT_EQ(next.ended.size(), 1u);
  EXPECT_EQ(next.ended[0].id, first);
  EXPECT_EQ(next.ended[0].views.size(), 100u);
  ASSERT_EQ(next.started.size(), 1u);
  EXPECT_NE(next.assigned[0], first);
}

TEST(Tracker, TellsTheFirstFrameOfItsOldestLiveTrack) {
  Tracker tracker(Tracker::Options{});
  EXPECT_FALSE(tracker.OldestLiveSequence().has_value());
  tracker.Process({At(2.0, 0.0)}, {}, 0.0, 7);
  tracker.Process({At(2.0, 0.0), At(-3.0, 0.0)}, {}, 0.1, 8);
  EXPECT_EQ(tracker.OldestLiveSequence(), 7u);
  // The box is no longer seen and its track ends; the other, begun at frame 8, is oldest.
  for (uint64_t k = 9; k < 40; ++k) tracker.Process({At(-3.0, 0.0)}, {}, 0.1 * static_cast<double>(k), k);
  EXPECT_EQ(tracker.OldestLiveSequence(), 8u);
  tracker.EndAll();
  EXPECT_FALSE(tracker.OldestLiveSequence().has_value());
}

TEST(Tracker, KeepsItsOlderViewsAsFloatsAndItsLatestAsItCame) {
  Tracker tracker(Tracker::Options{});
  // Two clusters of one chair in each frame, far from the origin (floats are coarsest
  // there): the latest view holds both clusters' points as doubles, older ones as floats.
  auto chair = [](double t, double dx) {
    Detection d{DetectionSource::kNovelty, {}, {}};
    for (int i = 0; i < 10; ++i) d.points.push_back({120.0 + dx + 0.0123457 * i, -80.0 + 0.01 * t});
    d.centroid = (d.points.front() + d.points.back()) / 2;
    return d;
  };
  std::vector<std::vector<Eigen::Vector2d>> sent;
  for (int k = 0; k < 5; ++k) {
    const Detection left = chair(k, 0.0), right = chair(k, 0.3);
    tracker.Process({left, right}, {}, 0.1 * k, static_cast<uint64_t>(k + 1));
    sent.push_back(left.points);
    sent.back().insert(sent.back().end(), right.points.begin(), right.points.end());
  }
  ASSERT_EQ(tracker.live().size(), 1u);
  const Track& track = tracker.live().begin()->second;
  ASSERT_EQ(track.views.size(), 5u);
  for (std::size_t v = 0; v < track.views.size(); ++v) {
    const TrackView& view = track.views[v];
    const bool latest = v + 1 == track.views.size();
    EXPECT_EQ(view.detection.points.empty(), !latest) << "view " << v;
    ASSERT_EQ(view.point_count(), 20u);
    std::size_t i = 0;
    view.ForEachPoint([&](const Eigen::Vector2d& p) {
      if (latest) {
        EXPECT_EQ(p, sent[v][i]);
      } else {
        EXPECT_LT((p - sent[v][i]).norm(), 1e-6) << "view " << v << " point " << i;
      }
      ++i;
    });
  }
}

}  // namespace
}  // namespace semap

#include "eval/live_truth.h"

#include <algorithm>
#include <limits>

namespace semap::eval {

void TrackTruth::Frame(const std::string& session, uint64_t sequence, const sim::FrameTruth& truth) {
  frames_[{session, sequence}] = truth.objects;
}

void TrackTruth::Detection(const std::string& session, uint64_t sequence, uint64_t track,
                           const Eigen::Vector2d& centroid) {
  auto frame = frames_.find({session, sequence});
  if (frame == frames_.end() || track == 0) return;
  int32_t nearest = -1;
  double best = options_.max_match_m;
  // The laser sweeps below a table's top: a laser track is of something on the floor,
  // however near a mug on the table above it stands. (Camera tracks are numbered from
  // kFirstCameraTrackId and may be of either.)
  const bool laser_track = track < options_.first_camera_track;
  for (const sim::ObjectTruth& o : frame->second) {
    if (laser_track && o.elevation_m > 0.0) continue;
    const double d = (Eigen::Vector2d(o.pose.x, o.pose.y) - centroid).norm();
    if (d < best) {
      best = d;
      nearest = o.id;
    }
  }
  ++votes_[{session, track}][nearest];  // -1: clutter, a vote against every object
}

int32_t TrackTruth::ObjectOf(const TrackKey& track) const {
  auto it = votes_.find(track);
  if (it == votes_.end()) return -1;
  int total = 0, most = 0;
  int32_t winner = -1;
  for (const auto& [object, n] : it->second) {
    total += n;
    if (object >= 0 && n > most) {
      most = n;
      winner = object;
    }
  }
  return total > 0 && most >= options_.min_majority * total ? winner : -1;
}

namespace {

// Each live object's observations of known truth, by true object.
std::map<uint64_t, std::map<int32_t, int>> TallyTruths(const std::vector<LearnedObservation>& observations) {
  std::map<uint64_t, std::map<int32_t, int>> tally;
  for (const LearnedObservation& o : observations) {
    if (o.truth >= 0 && o.live_object != 0) ++tally[o.live_object][o.truth];
  }
  return tally;
}

// The true object more than half of these are of; -1 for none.
int32_t MajorityOf(const std::map<int32_t, int>& truths) {
  int known = 0;
  for (const auto& [truth, n] : truths) known += n;
  const int32_t most = MostOf(truths);
  return most >= 0 && 2 * truths.at(most) > known ? most : -1;
}

}  // namespace

LiveCounts CountLive(const std::vector<LearnedObservation>& observations, int live_objects, uint32_t min_views,
                     std::optional<int32_t> walker) {
  LiveCounts counts;
  counts.observations = static_cast<int>(observations.size());
  counts.learned = live_objects;
  std::map<uint64_t, std::set<int32_t>> truths_of;  // live object -> true objects
  std::map<int32_t, uint64_t> first_object;         // true object -> live object of its first observation
  for (const LearnedObservation& o : observations) {
    if (o.truth < 0 || o.live_object == 0) continue;
    truths_of[o.live_object].insert(o.truth);
    auto [first, fresh] = first_object.try_emplace(o.truth, o.live_object);
    if (!fresh && o.views >= min_views) {
      const bool joined = !o.is_new && o.live_object == first->second;
      ++counts.reobservations;
      counts.joined += joined;
      if (o.truth != walker) {
        ++counts.reobservations_of_things;
        counts.joined_of_things += joined;
      }
    }
  }
  counts.distinct = static_cast<int>(first_object.size());
  std::map<int32_t, int> clean_per_truth;
  for (const auto& [object, truths] : truths_of) {
    if (truths.size() > 1) {
      ++counts.corrupted;
    } else {
      ++clean_per_truth[*truths.begin()];
    }
  }
  for (const auto& [truth, n] : clean_per_truth) counts.duplicates += n - 1;
  for (const auto& [object, truths] : TallyTruths(observations)) {
    int total = 0, most = 0;
    for (const auto& [truth, n] : truths) {
      total += n;
      most = std::max(most, n);
    }
    counts.attributed += total;
    counts.misattributed += total - most;
  }
  return counts;
}

int32_t MostOf(const std::map<int32_t, int>& truths) {
  int32_t best = -1;
  int most = 0;
  for (const auto& [truth, n] : truths) {
    if (n > most) {
      most = n;
      best = truth;
    }
  }
  return best;
}

std::map<std::string, RuleCounts> CountRules(const std::vector<LearnedObservation>& observations) {
  std::map<std::string, RuleCounts> counts;
  std::map<uint64_t, std::map<int32_t, int>> before;  // object id as reported -> truths of its observations
  std::set<int32_t> learned;                           // true objects seen so far
  for (const LearnedObservation& o : observations) {
    if (o.rule.empty()) continue;
    RuleCounts& c = counts[o.rule];
    ++c.decisions;
    if (o.truth < 0) {
      ++c.unknown;
      continue;
    }
    if (o.rule == "new") {
      ++(learned.contains(o.truth) ? c.wrong : c.right);
    } else if (const int32_t held = MostOf(before[o.object]); held < 0) {
      ++c.unknown;
    } else {
      ++(held == o.truth ? c.right : c.wrong);
    }
    ++before[o.object][o.truth];
    learned.insert(o.truth);
  }
  return counts;
}

std::map<int32_t, uint64_t> ObjectOfTruth(const std::vector<LearnedObservation>& observations) {
  std::map<int32_t, std::map<uint64_t, int>> tally;
  for (const LearnedObservation& o : observations) {
    if (o.truth >= 0 && o.live_object != 0) ++tally[o.truth][o.live_object];
  }
  std::map<int32_t, uint64_t> best;
  for (const auto& [truth, objects] : tally) {
    int most = 0;
    for (const auto& [object, n] : objects) {
      if (n > most) {
        most = n;
        best[truth] = object;
      }
    }
  }
  return best;
}

std::set<uint64_t> ObjectsMostlyOfThingsBut(const std::vector<LearnedObservation>& observations, int32_t but) {
  std::set<uint64_t> mostly;
  for (const auto& [object, truths] : TallyTruths(observations)) {
    const int32_t majority = MajorityOf(truths);
    if (majority > 0 && majority != but) mostly.insert(object);
  }
  return mostly;
}

std::set<uint64_t> ObjectsMostlyOf(const std::vector<LearnedObservation>& observations, int32_t truth) {
  std::set<uint64_t> mostly;
  for (const auto& [object, truths] : TallyTruths(observations)) {
    if (MajorityOf(truths) == truth) mostly.insert(object);
  }
  return mostly;
}

}  // namespace semap::eval

#ifndef SEMAP_EVAL_LIVE_TRUTH_H_
#define SEMAP_EVAL_LIVE_TRUTH_H_

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "robot-agent/sim/scenario.h"

namespace semap::eval {

// A session's track.
using TrackKey = std::pair<std::string, uint64_t>;

// Which real object each of the server's tracks followed, from the simulator's truth: each
// detection votes for the true object nearest its centroid at its frame.
class TrackTruth {
 public:
  struct Options {
    double max_match_m = 1.0;        // a detection farther than this from every object is clutter
    double min_majority = 0.7;       // a track is of an object if this share of its votes agree
    uint64_t first_camera_track = 1'000'000'000'000;  // SitePipeline's kFirstCameraTrackId
  };
  explicit TrackTruth(const Options& options) : options_(options) {}

  void Frame(const std::string& session, uint64_t sequence, const sim::FrameTruth& truth);
  void Detection(const std::string& session, uint64_t sequence, uint64_t track, const Eigen::Vector2d& centroid);
  // The track's true object, or -1 when its votes do not agree enough (or it had none).
  int32_t ObjectOf(const TrackKey& track) const;

 private:
  Options options_;
  std::map<std::pair<std::string, uint64_t>, std::vector<sim::ObjectTruth>> frames_;  // (session, seq)
  std::map<TrackKey, std::map<int32_t, int>> votes_;
};

// What one learned observation became, as the server reported it and as the truth says.
struct LearnedObservation {
  TrackKey track;
  int run = 0;
  uint32_t views = 0;        // the track's views (TrackEnded)
  uint64_t object = 0;       // Recognition.object_id when learned
  uint64_t refined_object = 0;  // the object a refinement's split moved it to (0: none)
  uint64_t live_object = 0;  // that id (or refined_object) resolved at the end (merges followed); 0: forgotten
  bool is_new = false;
  int32_t truth = -1;
  double score = 0.0;        // Recognition.score: inclusion in the object it looked most like
  uint64_t recognised = 0;   // that object
  std::string rule;          // Recognition.rule: which part of the object rule chose `object`
  std::string candidates;    // Recognition.candidates as "id:likeness:here:colour" (here 1 or 0), ';' between
  Eigen::Vector2d last_detection = Eigen::Vector2d::Zero();  // the track's last detection, map frame
  bool looking = false;      // learned while the robot looked again after its tour
};

// The object memory against the truth.
struct LiveCounts {
  int observations = 0;
  int distinct = 0;      // true objects with at least one learned observation of known truth
  int learned = 0;       // live objects at the end
  int corrupted = 0;     // live objects holding observations of more than one true object
  int duplicates = 0;    // uncorrupted live objects of a true object beyond its first
  int reobservations = 0, joined = 0;  // of tracks of >= min views of an object seen before
  // The same, leaving out the thing that moves on its own (`walker`): objects to find.
  int reobservations_of_things = 0, joined_of_things = 0;
  // Observations of known truth in a live object, and those of them not of the true
  // object most of that object's observations are of: a corrupted object that swallowed
  // ten others counts once above, and ten times here.
  int attributed = 0, misattributed = 0;
};
LiveCounts CountLive(const std::vector<LearnedObservation>& observations, int live_objects, uint32_t min_views,
                     std::optional<int32_t> walker);

// How each part of the object rule did, judged by what the server had said before: a join
// is right when the object it joined held mostly earlier observations of the same true
// object, and "new" is right when the true object had not been learned before. Unknown:
// the observation's truth, or every earlier observation's of that object, is unknown.
// (Earlier observations count under the id the server gave them then: merges since are
// not followed, as the decision could not see them.)
struct RuleCounts {
  int decisions = 0, right = 0, wrong = 0, unknown = 0;
};
std::map<std::string, RuleCounts> CountRules(const std::vector<LearnedObservation>& observations);

// The true object most of these observations (true object -> count) were of; -1 for none.
int32_t MostOf(const std::map<int32_t, int>& truths);

// For each true object, the live object holding most of its observations (0: none).
std::map<int32_t, uint64_t> ObjectOfTruth(const std::vector<LearnedObservation>& observations);

// The live objects most of whose observations of known truth are of `truth`.
std::set<uint64_t> ObjectsMostlyOf(const std::vector<LearnedObservation>& observations, int32_t truth);
// The live objects most of whose observations of known truth are of one true object, not
// `but` and not the static structure.
std::set<uint64_t> ObjectsMostlyOfThingsBut(const std::vector<LearnedObservation>& observations, int32_t but);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LIVE_TRUTH_H_

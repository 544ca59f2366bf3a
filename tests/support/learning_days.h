#ifndef SEMAP_TESTS_SUPPORT_LEARNING_DAYS_H_
#define SEMAP_TESTS_SUPPORT_LEARNING_DAYS_H_

// Days of learning in worlds of words whose truth a test knows: each view a set of
// words seen at a place in a session, learned through the one object-learning unit.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/memory/object_learning.h"

namespace semap::testing {

// A graph of the words [from, to) (TLD type), no edges.
inline GraphOfViews Words(int from, int to) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({DescriptorType::kTld, i});
  return g;
}

// A learning run: tracks numbered as they come, one clock (10 s a track).
struct LearningDays {
  explicit LearningDays(const ObjectLearning::Options& options = {}) : learning(options) {}

  // Learns a track of these words seen at `position` in `session`; the object it joined.
  ObjectId See(const std::string& session, const GraphOfViews& graph, Eigen::Vector2d position) {
    Observation o;
    o.graph = graph;
    o.length = static_cast<double>(graph.size());
    ObjectMemory::Where where;
    where.known = true;
    where.position = position;
    where.now = now += 10.0;
    where.session_id = session;
    where.track_id = ++track;
    return learning.Learn(std::move(o), where).object.object;
  }
  // Scans see through the object's last place until it counts as gone.
  void SeeGone(ObjectId id) {
    for (int i = 0; i < learning.objects().options().absence.scans_to_miss; ++i) {
      learning.mutable_objects().LookedAtPlace(id, PlaceLook::kSeenThrough, now += 1.0);
    }
  }
  RefineResult Refine() { return learning.Refine(now += 10.0); }
  const LearnedObject& Object(ObjectId id) const { return *learning.objects().Find(id); }
  std::size_t LiveObjects() const {
    std::size_t n = 0;
    for (const auto& [id, o] : learning.objects().objects()) n += o.alive();
    return n;
  }

  ObjectLearning learning;
  double now = 0.0;
  uint64_t track = 0;
};

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_LEARNING_DAYS_H_

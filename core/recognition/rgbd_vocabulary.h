#ifndef SEMAP_CORE_RECOGNITION_RGBD_VOCABULARY_H_
#define SEMAP_CORE_RECOGNITION_RGBD_VOCABULARY_H_

#include <vector>

#include "absl/status/status.h"
#include "core/description/descriptor.h"
#include "core/recognition/online_dictionary.h"
#include "core/recognition/word.h"

namespace semap {

// A site's words for RGB-D views: surflet, TBGR and colour-opponent descriptors (thesis
// 5.4.1), each turned into a word by the site's on-line dictionary of its type. One per
// site, beside the laser vocabulary.
class RgbdVocabulary {
 public:
  struct Options {
    // Re-tuned on our descriptors (docs/results.md, "RGB-D descriptors"): Table 5.2's
    // precise thresholds were set for the thesis's implementations. With ours, two views
    // of one object from within 17 degrees were within 0.05 of each other's surflet in
    // 18 % of pairs (0.03: 9 %), so at 0.04 nearly every view made a word of its own. These are where about 1 pair in
    // 20 of different objects falls within the threshold (colour: 12 %, the objects of
    // one colour), on 12 types seen from 24 bearings in the simulator's lab.
    double surflet_threshold = 0.13;  // Table 5.2: 0.04
    double tbgr_threshold = 0.1;      // 0.05
    double colour_threshold = 0.3;    // 0.5 (absolute differences, in [0, 2])
  };
  explicit RgbdVocabulary(const Options& options);

  // The words of a view's descriptors, learning new ones; descriptors of other types are
  // ignored.
  std::vector<Word> Learn(const std::vector<Descriptor>& descriptors);

  // Surflet, TBGR, colour: to persist.
  std::vector<OnlineDictionary*> dictionaries() { return {&surflet_, &tbgr_, &colour_}; }
  std::vector<const OnlineDictionary*> dictionaries() const { return {&surflet_, &tbgr_, &colour_}; }
  // As LaserVocabulary::Restore: INVALID_ARGUMENT for a type not used here,
  // FAILED_PRECONDITION for another threshold.
  absl::Status Restore(OnlineDictionary dictionary);
  bool Uses(DescriptorType type) const { return Find(type) != nullptr; }

 private:
  OnlineDictionary* Find(DescriptorType type);
  const OnlineDictionary* Find(DescriptorType type) const;

  OnlineDictionary surflet_, tbgr_, colour_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_RGBD_VOCABULARY_H_

#ifndef SEMAP_CORE_RECOGNITION_LASER_VOCABULARY_H_
#define SEMAP_CORE_RECOGNITION_LASER_VOCABULARY_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "core/description/laser_descriptors.h"
#include "core/recognition/online_dictionary.h"
#include "core/recognition/word.h"

namespace semap {

// A site's words for laser views: each view gets a TLD and a size descriptor (the laser
// descriptors of thesis 5.4.1), each turned into a word by the site's on-line dictionary
// of that type. One per site, shared by its sessions, so that a word means one thing.
class LaserVocabulary {
 public:
  struct Options {
    TldOptions tld;
    // Table 5.2's precise thresholds: the thesis's best (81 % against 72 % coarse).
    double tld_threshold = DefaultDictionaryThreshold(DescriptorType::kTld, DictionaryPrecision::kPrecise);
    double size_threshold = DefaultDictionaryThreshold(DescriptorType::kSize, DictionaryPrecision::kPrecise);
  };
  explicit LaserVocabulary(const Options& options);

  // The words of a view (its points, in any frame), learning new ones; empty when the
  // view has too few points to describe.
  std::vector<Word> Learn(const std::vector<Eigen::Vector2d>& points);

  // The dictionaries, TLD then size: to persist.
  std::vector<OnlineDictionary*> dictionaries() { return {&tld_, &size_}; }
  std::vector<const OnlineDictionary*> dictionaries() const { return {&tld_, &size_}; }
  // Replaces a dictionary by a restored one of the same type: INVALID_ARGUMENT for a type
  // not used here, FAILED_PRECONDITION for another threshold (its words would mean
  // something else).
  absl::Status Restore(OnlineDictionary dictionary);

 private:
  Options options_;
  OnlineDictionary tld_, size_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_LASER_VOCABULARY_H_

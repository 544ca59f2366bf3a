#ifndef SEMAP_CORE_RECOGNITION_ONLINE_DICTIONARY_H_
#define SEMAP_CORE_RECOGNITION_ONLINE_DICTIONARY_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "core/description/descriptor.h"

namespace semap {

// Thesis Table 5.2 (and Table 4.1 for PPLD, which chapter 5 no longer uses).
enum class DictionaryPrecision { kPrecise, kCoarse };
double DefaultDictionaryThreshold(DescriptorType type, DictionaryPrecision precision);

// The on-line dictionary of thesis Algorithm 2 (Filliat 2007), one per descriptor type: a
// descriptor gets the nearest word within the threshold, or becomes a new word. Words are
// numbered 0, 1, 2, ... in order of creation and never change.
class OnlineDictionary {
 public:
  struct Options {
    DescriptorType type = DescriptorType::kTld;
    double threshold = 0.05;  // Table 5.2, precise TLD
  };

  explicit OnlineDictionary(const Options& options) : options_(options) {}

  // Algorithm 2: the nearest word's id if it is closer than the threshold, else a new word.
  int32_t Learn(const std::vector<float>& descriptor);

  // The nearest word closer than the threshold, without learning: for queries.
  std::optional<int32_t> Find(const std::vector<float>& descriptor) const;

  // Restoring from storage: words must come in id order, 0 first.
  absl::Status Restore(int32_t id, std::vector<float> descriptor);

  const Options& options() const { return options_; }
  std::size_t size() const { return words_.size(); }
  const std::vector<float>& word(int32_t id) const { return words_[static_cast<std::size_t>(id)]; }
  // Words created since the last MarkStored(): what a flush must write.
  int32_t first_unstored() const { return first_unstored_; }
  void MarkStored() { first_unstored_ = static_cast<int32_t>(words_.size()); }

 private:
  Options options_;
  std::vector<std::vector<float>> words_;
  int32_t first_unstored_ = 0;
};

// Whether a stored dictionary may replace `ours`: FAILED_PRECONDITION when its threshold
// differs (its words would mean something else).
absl::Status CheckRestorable(const OnlineDictionary& ours, const OnlineDictionary& stored);

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_ONLINE_DICTIONARY_H_

#include "core/recognition/online_dictionary.h"

#include "absl/strings/str_cat.h"

namespace semap {

double DefaultDictionaryThreshold(DescriptorType type, DictionaryPrecision precision) {
  const bool precise = precision == DictionaryPrecision::kPrecise;
  switch (type) {
    case DescriptorType::kPpld: return 0.03;  // Table 4.1's operating point (4.4.2)
    case DescriptorType::kTld: return precise ? 0.05 : 0.1;
    case DescriptorType::kSize: return precise ? 0.0025 : 0.01;
    case DescriptorType::kSurflet: return precise ? 0.04 : 0.05;
    case DescriptorType::kTbgr: return precise ? 0.05 : 0.1;
    case DescriptorType::kColour: return precise ? 0.5 : 1.5;
  }
  return 0.05;
}

std::optional<int32_t> OnlineDictionary::Find(const std::vector<float>& descriptor) const {
  // A linear scan with early abandoning: a word's distance stops being summed once it
  // exceeds the best so far (or the threshold), and most words are far.
  double best = options_.threshold;
  std::optional<int32_t> nearest;
  for (std::size_t i = 0; i < words_.size(); ++i) {
    const double d = DescriptorDistanceBounded(options_.type, descriptor, words_[i], best);
    if (d < best) {
      best = d;
      nearest = static_cast<int32_t>(i);
    }
  }
  return nearest;
}

int32_t OnlineDictionary::Learn(const std::vector<float>& descriptor) {
  if (std::optional<int32_t> found = Find(descriptor)) return *found;
  words_.push_back(descriptor);
  return static_cast<int32_t>(words_.size() - 1);
}

absl::Status OnlineDictionary::Restore(int32_t id, std::vector<float> descriptor) {
  if (id != static_cast<int32_t>(words_.size())) {
    return absl::DataLossError(absl::StrCat("dictionary ", DescriptorTypeName(options_.type), ": word ", id,
                                            " restored where word ", words_.size(), " was expected"));
  }
  if (!words_.empty() && descriptor.size() != words_.front().size()) {
    return absl::DataLossError(absl::StrCat("dictionary ", DescriptorTypeName(options_.type), ": word ", id, " has ",
                                            descriptor.size(), " values, word 0 has ", words_.front().size()));
  }
  words_.push_back(std::move(descriptor));
  first_unstored_ = static_cast<int32_t>(words_.size());
  return absl::OkStatus();
}

absl::Status CheckRestorable(const OnlineDictionary& ours, const OnlineDictionary& stored) {
  if (ours.options().threshold == stored.options().threshold) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat("the stored ", DescriptorTypeName(stored.options().type),
                                                    " dictionary has threshold ", stored.options().threshold,
                                                    "; this server uses ", ours.options().threshold));
}

}  // namespace semap

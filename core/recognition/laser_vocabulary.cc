#include "core/recognition/laser_vocabulary.h"

#include <optional>

#include "absl/strings/str_cat.h"

namespace semap {

LaserVocabulary::LaserVocabulary(const Options& options)
    : options_(options),
      tld_({DescriptorType::kTld, options.tld_threshold}),
      size_({DescriptorType::kSize, options.size_threshold}) {}

std::vector<Word> LaserVocabulary::Learn(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Word> words;
  if (std::optional<Descriptor> tld = ComputeTld(points, options_.tld)) {
    words.push_back({DescriptorType::kTld, tld_.Learn(tld->values)});
  }
  if (std::optional<Descriptor> size = ComputeSize(points)) {
    words.push_back({DescriptorType::kSize, size_.Learn(size->values)});
  }
  return words;
}

absl::Status LaserVocabulary::Restore(OnlineDictionary dictionary) {
  const DescriptorType type = dictionary.options().type;
  OnlineDictionary* target = type == DescriptorType::kTld ? &tld_ : type == DescriptorType::kSize ? &size_ : nullptr;
  if (!target) {
    return absl::InvalidArgumentError(absl::StrCat("laser views use no ", DescriptorTypeName(type), " dictionary"));
  }
  if (absl::Status same = CheckRestorable(*target, dictionary); !same.ok()) return same;
  *target = std::move(dictionary);
  return absl::OkStatus();
}

}  // namespace semap

#include "core/recognition/rgbd_vocabulary.h"

#include "absl/strings/str_cat.h"

namespace semap {

RgbdVocabulary::RgbdVocabulary(const Options& options)
    : surflet_({DescriptorType::kSurflet, options.surflet_threshold}),
      tbgr_({DescriptorType::kTbgr, options.tbgr_threshold}),
      colour_({DescriptorType::kColour, options.colour_threshold}) {}

OnlineDictionary* RgbdVocabulary::Find(DescriptorType type) {
  return const_cast<OnlineDictionary*>(static_cast<const RgbdVocabulary*>(this)->Find(type));
}

const OnlineDictionary* RgbdVocabulary::Find(DescriptorType type) const {
  switch (type) {
    case DescriptorType::kSurflet: return &surflet_;
    case DescriptorType::kTbgr: return &tbgr_;
    case DescriptorType::kColour: return &colour_;
    default: return nullptr;
  }
}

std::vector<Word> RgbdVocabulary::Learn(const std::vector<Descriptor>& descriptors) {
  std::vector<Word> words;
  for (const Descriptor& d : descriptors) {
    if (OnlineDictionary* dictionary = Find(d.type)) words.push_back({d.type, dictionary->Learn(d.values)});
  }
  return words;
}

absl::Status RgbdVocabulary::Restore(OnlineDictionary dictionary) {
  const DescriptorType type = dictionary.options().type;
  OnlineDictionary* target = Find(type);
  if (!target) return absl::InvalidArgumentError(absl::StrCat("RGB-D views use no ", DescriptorTypeName(type), " dictionary"));
  if (absl::Status same = CheckRestorable(*target, dictionary); !same.ok()) return same;
  *target = std::move(dictionary);
  return absl::OkStatus();
}

}  // namespace semap

#include "core/memory/label_check.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace semap {
namespace {

// The length of the UTF-8 sequence starting with `lead`, or 0 if it cannot start one.
int SequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return 2;
  if (lead >= 0xE0 && lead <= 0xEF) return 3;
  if (lead >= 0xF0 && lead <= 0xF4) return 4;
  return 0;
}

}  // namespace

absl::StatusOr<std::string> CheckObjectLabel(const std::string& label, std::size_t max_characters) {
  const std::string name(absl::StripAsciiWhitespace(label));
  std::size_t characters = 0;
  for (std::size_t i = 0; i < name.size();) {
    const auto lead = static_cast<unsigned char>(name[i]);
    const int length = SequenceLength(lead);
    if (length == 0 || i + length > name.size()) {
      return absl::InvalidArgumentError(absl::StrCat("label is not valid UTF-8 (byte ", i, ")"));
    }
    for (int k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(name[i + k]) & 0xC0) != 0x80) {
        return absl::InvalidArgumentError(absl::StrCat("label is not valid UTF-8 (byte ", i + k, ")"));
      }
    }
    if (length == 1 && (lead < 0x20 || lead == 0x7F)) {
      return absl::InvalidArgumentError(
          absl::StrCat("label holds control character 0x", absl::Hex(lead), " at byte ", i, "; names are printable text"));
    }
    i += length;
    ++characters;
  }
  if (characters > max_characters) {
    return absl::InvalidArgumentError(
        absl::StrCat("label has ", characters, " characters; at most ", max_characters));
  }
  return name;
}

}  // namespace semap

#ifndef SEMAP_CORE_MEMORY_LABEL_CHECK_H_
#define SEMAP_CORE_MEMORY_LABEL_CHECK_H_

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"

namespace semap {

// An object's name as people give it: surrounding white space is dropped, and what is
// left must be valid UTF-8 of at most `max_characters` characters with no control
// characters. Empty means "no name". INVALID_ARGUMENT says what is wrong.
absl::StatusOr<std::string> CheckObjectLabel(const std::string& label, std::size_t max_characters);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_LABEL_CHECK_H_

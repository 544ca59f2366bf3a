#include "storage/write_faults.h"

namespace semap::storage {

void WriteFaults::Arm(int64_t n, absl::Status error, bool only_one) {
  std::lock_guard<std::mutex> lock(mutex_);
  writes_ = 0;
  fail_from_ = n;
  only_one_ = only_one;
  error_ = std::move(error);
}

void WriteFaults::Disarm() {
  std::lock_guard<std::mutex> lock(mutex_);
  fail_from_ = 0;
}

absl::Status WriteFaults::Check() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++writes_;
  if (fail_from_ == 0 || writes_ < fail_from_) return absl::OkStatus();
  if (only_one_ && writes_ > fail_from_) return absl::OkStatus();
  return error_;
}

int64_t WriteFaults::writes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writes_;
}

}  // namespace semap::storage

#ifndef SEMAP_STORAGE_WRITE_FAULTS_H_
#define SEMAP_STORAGE_WRITE_FAULTS_H_

#include <cstdint>
#include <mutex>

#include "absl/status/status.h"

namespace semap::storage {

// Makes a database's writes fail on demand, as a full disk or a failing device would
// (the idea of LevelDB's fault-injection Env): tests reach the failure handling of every
// write path by failing the first write, then the second, and so on. A write is one step
// of a statement that changes the database, or a COMMIT. Inert unless a test arms it.
class WriteFaults {
 public:
  // Writes from the `n`th one counted from now (1: the next) fail with `error`, until
  // Disarm. `only_one`: just that one fails, and later writes succeed again.
  void Arm(int64_t n, absl::Status error, bool only_one = false);
  void Disarm();
  // Called before each write: counts it and says whether it may go ahead.
  absl::Status Check();
  // Writes counted since the last Arm (or since creation).
  int64_t writes() const;

 private:
  mutable std::mutex mutex_;
  int64_t writes_ = 0;
  int64_t fail_from_ = 0;  // 0: never
  bool only_one_ = false;
  absl::Status error_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_WRITE_FAULTS_H_

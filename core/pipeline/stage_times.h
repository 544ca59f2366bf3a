#ifndef SEMAP_CORE_PIPELINE_STAGE_TIMES_H_
#define SEMAP_CORE_PIPELINE_STAGE_TIMES_H_

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace semap {

// The steps of SitePipeline::ProcessFrame, in the order a frame goes through them.
enum class PipelineStage : std::size_t {
  kCheck,          // validation, sequence and map-extent checks
  kDistanceField,  // bringing the distance field up to date with the static map
  kPlace,          // localisation (or the defining session's own pose)
  kRgbdAttach,     // joining described camera views to their tracks
  kDetect,         // novelty detection and segmentation
  kTrack,          // the tracker
  kDescribe,       // each updated track's view described and added to its graph-of-views
  kRecognise,      // provisional recognition of live tracks
  kLearn,          // learning the ended tracks and the object memory's step
  kRgbdSubmit,     // handing a camera frame to the worker
  kLookAround,     // the object memory checking the places the scan shows
  kMapInsert,      // folding the scan into the static map
  kBook,           // the session's record
  kCount,
};

constexpr std::size_t kPipelineStageCount = static_cast<std::size_t>(PipelineStage::kCount);

std::string_view StageName(PipelineStage stage);

// Wall-clock time spent in each stage, summed over the frames processed: what a profile
// of the live service shows without a profiler (bench/pipeline reports it as shares).
// Two clock readings a stage cost about 50 ns, far below a stage's own cost.
struct StageTimes {
  std::array<double, kPipelineStageCount> seconds{};
  uint64_t frames = 0;

  double Total() const;
  double& operator[](PipelineStage stage) { return seconds[static_cast<std::size_t>(stage)]; }
  double operator[](PipelineStage stage) const { return seconds[static_cast<std::size_t>(stage)]; }
};

// Adds the time from its making to its end to one stage.
class StageTimer {
 public:
  StageTimer(StageTimes& times, PipelineStage stage)
      : times_(times), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    times_[stage_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageTimes& times_;
  const PipelineStage stage_;
  const std::chrono::steady_clock::time_point start_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_STAGE_TIMES_H_

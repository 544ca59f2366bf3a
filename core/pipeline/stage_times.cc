#include "core/pipeline/stage_times.h"

#include <numeric>

namespace semap {

std::string_view StageName(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::kCheck: return "check";
    case PipelineStage::kDistanceField: return "distance_field";
    case PipelineStage::kPlace: return "place";
    case PipelineStage::kRgbdAttach: return "rgbd_attach";
    case PipelineStage::kDetect: return "detect";
    case PipelineStage::kTrack: return "track";
    case PipelineStage::kDescribe: return "describe";
    case PipelineStage::kRecognise: return "recognise";
    case PipelineStage::kLearn: return "learn";
    case PipelineStage::kRgbdSubmit: return "rgbd_submit";
    case PipelineStage::kLookAround: return "look_around";
    case PipelineStage::kMapInsert: return "map_insert";
    case PipelineStage::kBook: return "book";
    case PipelineStage::kCount: break;
  }
  return "unknown";
}

double StageTimes::Total() const { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }

}  // namespace semap

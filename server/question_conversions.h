#ifndef SEMAP_SERVER_QUESTION_CONVERSIONS_H_
#define SEMAP_SERVER_QUESTION_CONVERSIONS_H_

// Questions (core/memory/questions.h) -> wire, with the picture a person answers from.

#include "absl/status/statusor.h"
#include "core/mapping/occupancy_grid.h"
#include "core/memory/object_memory.h"
#include "core/memory/questions.h"
#include "semap/v1/objects.pb.h"

namespace semap::server {

struct QuestionPictureOptions {
  double margin_m = 2.0;      // the map drawn this far beyond the objects' places
  double max_side_m = 60.0;   // and never wider: two places farther apart are drawn cut
};

// The question with its objects as they are now; with `picture`, the static map round
// their last places, each marked (none when the map holds nothing there).
v1::Question ToProto(const Question& question, const ObjectMemory& objects, const OccupancyGrid& grid,
                                     bool picture, const QuestionPictureOptions& options = {});

}  // namespace semap::server

#endif  // SEMAP_SERVER_QUESTION_CONVERSIONS_H_

#include "server/question_conversions.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/mapping/map_render.h"
#include "server/object_conversions.h"

namespace semap::server {
namespace {

// The map round the places, each marked with its object's id (and name).
absl::StatusOr<std::string> Picture(const std::vector<const LearnedObject*>& shown, const OccupancyGrid& grid,
                                    const QuestionPictureOptions& options) {
  Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300), high = -low;
  std::vector<MapMark> marks;
  for (const LearnedObject* o : shown) {
    if (!o->last) continue;
    low = low.cwiseMin(o->last->position);
    high = high.cwiseMax(o->last->position);
    marks.push_back({o->last->position, o->label.empty() ? absl::StrCat(o->id) : absl::StrCat(o->id, " ", o->label),
                     !o->label.empty()});
  }
  if (marks.empty()) return absl::FailedPreconditionError("the objects asked about have no place to draw");
  const Eigen::Vector2d middle = (low + high) / 2;
  const Eigen::Vector2d half = ((high - low) / 2).array().min(options.max_side_m / 2 - options.margin_m).matrix() +
                               Eigen::Vector2d::Constant(options.margin_m);
  const CellBounds window{grid.CellOf(middle - half), grid.CellOf(middle + half)};
  const std::optional<RasterMap> map = Rasterise(grid, window);
  if (!map) return absl::FailedPreconditionError("the map holds nothing round the objects asked about");
  absl::StatusOr<std::vector<uint8_t>> png = EncodeMarkedPng(*map, marks);
  if (!png.ok()) return png.status();
  return std::string(png->begin(), png->end());
}

}  // namespace

v1::Question ToProto(const Question& question, const ObjectMemory& objects, const OccupancyGrid& grid, bool picture,
                     const QuestionPictureOptions& options) {
  v1::Question out;
  out.set_question_id(question.id);
  out.set_kind(question.kind == QuestionKind::kSameThing ? v1::Question::KIND_SAME_THING : v1::Question::KIND_WHAT_IS_IT);
  std::vector<const LearnedObject*> shown;
  if (const LearnedObject* o = objects.Find(question.object)) {
    *out.mutable_object() = ToSummary(*o);
    shown.push_back(o);
  }
  if (const LearnedObject* o = objects.Find(question.other)) {
    *out.mutable_other() = ToSummary(*o);
    shown.push_back(o);
  }
  out.set_likeness(question.likeness);
  out.set_why(question.why);
  if (picture) {
    // Without a map round them (or a place), the question is asked without its picture.
    if (absl::StatusOr<std::string> png = Picture(shown, grid, options); png.ok()) out.set_picture_png(std::move(*png));
  }
  return out;
}

}  // namespace semap::server

#ifndef SEMAP_STORAGE_GRAPH_CODEC_H_
#define SEMAP_STORAGE_GRAPH_CODEC_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/recognition/graph_of_views.h"

namespace semap::storage {

// A graph-of-views as a blob: "GOV1", the node and edge counts (uint32), then each node as
// (uint8 type, int32 word) and each edge as two such nodes, little-endian.
std::vector<uint8_t> EncodeGraph(const GraphOfViews& graph);
// DATA_LOSS, saying what is wrong, for a blob that is not one.
absl::StatusOr<GraphOfViews> DecodeGraph(std::span<const uint8_t> blob);

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_GRAPH_CODEC_H_

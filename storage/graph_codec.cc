#include "storage/graph_codec.h"

#include <bit>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace semap::storage {
namespace {

static_assert(std::endian::native == std::endian::little, "graph blobs are little-endian");
constexpr char kMagic[4] = {'G', 'O', 'V', '1'};
constexpr std::size_t kWordBytes = 5;

void PutWord(std::vector<uint8_t>& out, const Word& w) {
  out.push_back(static_cast<uint8_t>(w.type));
  uint8_t id[4];
  std::memcpy(id, &w.id, 4);
  out.insert(out.end(), id, id + 4);
}

Word GetWord(const uint8_t* at) {
  Word w;
  w.type = static_cast<DescriptorType>(at[0]);
  std::memcpy(&w.id, at + 1, 4);
  return w;
}

}  // namespace

std::vector<uint8_t> EncodeGraph(const GraphOfViews& graph) {
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  const auto nodes = static_cast<uint32_t>(graph.nodes().size()), edges = static_cast<uint32_t>(graph.edges().size());
  uint8_t counts[8];
  std::memcpy(counts, &nodes, 4);
  std::memcpy(counts + 4, &edges, 4);
  out.insert(out.end(), counts, counts + 8);
  out.reserve(out.size() + kWordBytes * (nodes + 2 * edges));
  for (const Word& n : graph.nodes()) PutWord(out, n);
  for (const WordPair& e : graph.edges()) {
    PutWord(out, e.first);
    PutWord(out, e.second);
  }
  return out;
}

absl::StatusOr<GraphOfViews> DecodeGraph(std::span<const uint8_t> blob) {
  if (blob.size() < 12 || std::memcmp(blob.data(), kMagic, 4) != 0) {
    return absl::DataLossError(absl::StrCat("a stored graph-of-views of ", blob.size(), " bytes lacks its GOV1 header"));
  }
  uint32_t nodes = 0, edges = 0;
  std::memcpy(&nodes, blob.data() + 4, 4);
  std::memcpy(&edges, blob.data() + 8, 4);
  const uint64_t expected = 12 + kWordBytes * (static_cast<uint64_t>(nodes) + 2 * static_cast<uint64_t>(edges));
  if (blob.size() != expected) {
    return absl::DataLossError(absl::StrCat("a stored graph-of-views says ", nodes, " nodes and ", edges, " edges (",
                                            expected, " bytes) but has ", blob.size(), " bytes"));
  }
  GraphOfViews graph;
  const uint8_t* at = blob.data() + 12;
  for (uint32_t k = 0; k < nodes; ++k, at += kWordBytes) {
    const Word w = GetWord(at);
    if (static_cast<int>(w.type) >= kDescriptorTypeCount) {
      return absl::DataLossError(absl::StrCat("a stored graph-of-views has a node of unknown type ", static_cast<int>(w.type)));
    }
    graph.AddNode(w);
  }
  for (uint32_t k = 0; k < edges; ++k, at += 2 * kWordBytes) {
    const Word a = GetWord(at), b = GetWord(at + kWordBytes);
    if (!graph.Contains(a) || !graph.Contains(b)) {
      return absl::DataLossError("a stored graph-of-views has an edge between words it does not hold");
    }
    graph.AddEdge(a, b);
  }
  return graph;
}

}  // namespace semap::storage

#ifndef SEMAP_CORE_RECOGNITION_SIMILARITY_H_
#define SEMAP_CORE_RECOGNITION_SIMILARITY_H_

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/recognition/graph_of_views.h"

namespace semap {

struct SimilarityOptions {
  // normalized_jmi's max_modalities (5.7): the modalities the system can have. Five
  // descriptor types (the thesis's) give 5 node modalities and 15 edge type pairs.
  int max_modalities = 20;
};

// The one-to-one similarities of thesis 5.3.3, I the query and J the model compared.
double IntersectionSizeSimilarity(const GraphOfViews& i, const GraphOfViews& j);       // 5.1
double InclusionDegree(const GraphOfViews& i, const GraphOfViews& j);                  // 5.2
double IntersectionOverUnion(const GraphOfViews& i, const GraphOfViews& j);            // 5.3
double MaxComponent(const GraphOfViews& i, const GraphOfViews& j);                     // 5.4
double ModalitiesMatch(const GraphOfViews& i, const GraphOfViews& j);                  // 5.5
double JointModalitiesIntersection(const GraphOfViews& i, const GraphOfViews& j);      // 5.6
double NormalizedJmi(const GraphOfViews& i, const GraphOfViews& j, int max_modalities);  // 5.7
// 5.8, divided by the number of modalities of I: the formula as printed sums per-type
// fractions (1.5 in the thesis's example) while the text quotes 0.5 for it.
double PerModalitiesInclusion(const GraphOfViews& i, const GraphOfViews& j);
// Not the thesis's: |I n J| / min(|I|, |J|), the larger of the two inclusion degrees, so
// symmetric. A partial model wholly inside a longer one scores 1 whichever is the query,
// where intersection over union falls as the longer one grows; the consolidating graph
// clusterer weighs its edges with it (docs/results.md).
double OverlapCoefficient(const GraphOfViews& i, const GraphOfViews& j);

// A similarity chosen by name, scoring a query against every model of a gallery (higher
// is more similar). One-to-one functions ignore the rest of the gallery; tf_idf (5.9 to
// 5.11) and modalities_consensus (5.12) use it.
class GraphSimilarity {
 public:
  virtual ~GraphSimilarity() = default;
  virtual std::string_view name() const = 0;
  virtual std::vector<double> Scores(const GraphOfViews& query, const std::vector<const GraphOfViews*>& gallery) const = 0;
};

// The names MakeGraphSimilarity knows: the thesis's ten, then "nodes_only" and
// "edges_only" (the intersection counted over nodes or edges alone, Table 5.4), then
// "overlap_coefficient".
const std::vector<std::string>& GraphSimilarityNames();
// Nullptr for an unknown name.
std::unique_ptr<GraphSimilarity> MakeGraphSimilarity(std::string_view name, const SimilarityOptions& options = {});

// The index of the best-scoring model (the first on ties), or -1 for an empty gallery.
int BestMatch(const std::vector<double>& scores);

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_SIMILARITY_H_

#ifndef SEMAP_STORAGE_LEARNER_REPOSITORY_H_
#define SEMAP_STORAGE_LEARNER_REPOSITORY_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/learning/cluster_memory.h"
#include "storage/database.h"

namespace semap::storage {

// A site's learner memory (thesis 6.3.3): models as observations, its clusters,
// the similarity edges, and the ids the learner continues from. A save after each
// learning step, in one transaction, makes a restarted learner continue exactly where it
// stopped.
class LearnerRepository {
 public:
  explicit LearnerRepository(Database& db) : db_(db) {}

  // Writes the memory's state: new models are inserted and models it dropped deleted
  // (their edges and memberships go with them); clusters are kept by id, so the names
  // people gave objects stay; edges and memberships are rewritten. `clusterer` names the
  // learner, which a load checks.
  absl::Status Save(absl::string_view site_id, absl::string_view clusterer, const ClusterMemory& memory, double now);

  // The stored memory (empty, with `clusterer` unset, if the site never learned). Any
  // inconsistency is DATA_LOSS naming it.
  struct Loaded {
    std::string clusterer;
    ClusterMemory memory;
  };
  absl::StatusOr<Loaded> Load(absl::string_view site_id);

 private:
  // One save per part of the memory, each inside Save's transaction.
  absl::StatusOr<std::map<uint64_t, int64_t>> SaveModels(absl::string_view site_id, const ClusterMemory& memory);
  // A new model's parts (a union's), under its observation row.
  absl::Status SaveParts(Statement& insert, int64_t row, const Observation& model);
  absl::Status SaveEdges(absl::string_view site_id, absl::string_view clusterer, const ClusterMemory& memory,
                         const std::map<uint64_t, int64_t>& model_rows);
  struct StoredClusters {
    std::map<uint64_t, int64_t> rows;         // cluster id -> row
    std::map<int64_t, int64_t> members;       // observation row -> cluster row
    std::map<int64_t, std::size_t> sizes;     // cluster row -> members stored
  };
  absl::StatusOr<StoredClusters> DropRemovedClusters(absl::string_view site_id, const ClusterMemory& memory);
  absl::Status SaveClusters(absl::string_view site_id, const ClusterMemory& memory,
                            const std::map<uint64_t, int64_t>& model_rows, double now);
  absl::Status SaveState(absl::string_view site_id, absl::string_view clusterer, const ClusterMemory& memory);
  // One load per part, each inside Load's transaction. `model_of` maps observation rows to
  // the model ids LoadModels restored.
  using ModelOfRow = std::map<int64_t, ModelId>;
  absl::StatusOr<ModelOfRow> LoadModels(absl::string_view site_id, ClusterMemory& memory);
  // Union models' parts, by observation row.
  absl::StatusOr<std::map<int64_t, std::vector<Observation>>> LoadParts(absl::string_view site_id);
  absl::Status LoadEdges(absl::string_view site_id, const ModelOfRow& model_of, ClusterMemory& memory);
  absl::Status LoadClusters(absl::string_view site_id, const ModelOfRow& model_of, ClusterMemory& memory);

  Database& db_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_LEARNER_REPOSITORY_H_

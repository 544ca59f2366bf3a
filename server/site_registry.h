#ifndef SEMAP_SERVER_SITE_REGISTRY_H_
#define SEMAP_SERVER_SITE_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/pipeline/session_pruning.h"
#include "core/pipeline/site_pipeline.h"
#include "server/object_event_hub.h"
#include "storage/site_directory.h"
#include "storage/site_file.h"

namespace semap::server {

// What of a session is stored: every accepted frame up to `sequence`, and the first frame
// of the oldest track open then (SessionRecord::replay_from), from which a robot resuming
// after a restart sends its frames again.
struct DurablePoint {
  uint64_t sequence = 0;
  uint64_t replay_from = 0;
  // What a session record, once stored, makes durable.
  static DurablePoint Of(const SessionRecord& stored) { return {stored.last_sequence, stored.replay_from}; }
};

// What ingesting one frame produced, for the PerceptionEvents.
struct IngestResult {
  FrameResult frame;
  DurablePoint durable;  // of the frame's session
  // The names of the objects the frame's recognitions mention.
  std::map<ObjectId, std::string> labels;
  // Not OK when storing what was due failed: the frame is applied in memory and stored
  // with the next store that succeeds; `durable` stands still until then.
  absl::Status storage;
};

// The sites the server knows, each with its own pipeline (loaded from storage on first
// use) behind its own mutex: frames of one site are processed one at a time, in the
// order they arrive, while different sites proceed in parallel.
//
// Each site is kept in a file of its own (storage/site_directory.h), opened while the site
// is loaded, so sites store in parallel and a damaged file fails only its own site's calls.
// Persistence is batched: what a site's frames changed (map tiles, sessions, learning,
// objects) is written together in one transaction once a session has sent
// `flush_every_frames` frames since the last store (whichever session gets there first:
// a site's robots are stored together, so a site of five robots stores as often as a site
// of one), when a stream ends, at shutdown, and at once after a change no frame made (a
// name, an answer, the idle sweep). A crash therefore loses at most the last batch of a
// site, never half of one, FrameAccepted.durable_sequence tells the robot what is safe,
// and watchers hear of object changes once they are stored.
class SiteRegistry {
 public:
  struct Options {
    SitePipeline::Options pipeline;
    int flush_every_frames = 20;  // of one session: half a second of a 40 Hz laser
    std::size_t watch_queue = 1024;  // object events a watcher may fall behind
    // A site whose stored state cannot be loaded is refused with the same error for this
    // long before loading is tried again, rather than re-read from SQLite on every frame.
    double load_retry_s = 30.0;
    // A site unused this long is stored and released from memory (loaded again when next
    // used); at most this many are held at once, beyond which a new one is refused
    // (RESOURCE_EXHAUSTED).
    double release_idle_site_s = 1800.0;
    std::size_t max_loaded_sites = 256;
    // The maps of the loaded sites (SitePipeline::MapMemoryBytes) may take this much
    // together; beyond it the least recently used sites are stored and released, oldest
    // use first, all but the one used last (0: no budget).
    std::size_t memory_budget_bytes = 0;
    // Sessions' records kept per site (forgotten at load and at each store).
    SessionPruneOptions sessions;
    // A site that learned something and has had no frame for this long is refined with
    // hindsight (ObjectLearning::Refine) once, and so is one that learned and is released
    // first; 0: only when asked (Objects.Refine). What a site learned before a restart is
    // refined only when asked or when it learns again.
    double refine_idle_s = 600.0;
    // After this many storage writes failed in a row (a full or failing disk) the server
    // reports itself unhealthy (grpc.health.v1 NOT_SERVING) until one succeeds again.
    int unhealthy_after_storage_failures = 3;
  };

  // Stores of a site's changes that failed, whatever asked for them (a frame, a stream's
  // end, a name, the idle sweeper's track ends and releases; not CreateMap or DeleteMap,
  // which answer their caller): reported by Maps.ListMaps and health. Counted across
  // sites, so one site failing while others store resets the run of failures.
  struct StorageHealth {
    uint64_t failures = 0;        // since the server started
    uint64_t failures_in_a_row = 0;
    std::string last_error;       // of the latest failure
    bool healthy = true;          // failures_in_a_row under unhealthy_after_storage_failures
  };

  SiteRegistry(storage::SiteDirectory& directory, const Options& options);
  SiteRegistry(const SiteRegistry&) = delete;
  SiteRegistry& operator=(const SiteRegistry&) = delete;

  // resolution_m 0 means the default; ALREADY_EXISTS, INVALID_ARGUMENT.
  absl::StatusOr<storage::SiteRecord> CreateSite(const std::string& site_id,
                                                 const std::string& display_name,
                                                 double resolution_m);
  absl::Status DeleteSite(const std::string& site_id);
  absl::StatusOr<std::vector<storage::SiteRecord>> ListSites();

  // Processes one frame of its site; NOT_FOUND for an unknown site, or the pipeline's
  // rejection.
  absl::StatusOr<IngestResult> Ingest(const SensorFrame& frame);

  // Ends a session's open tracks and learns them (its stream ended), storing what that
  // changed. OK with nothing ended for an unknown site or session.
  absl::StatusOr<IngestResult> EndSessionTracks(const std::string& site_id, const std::string& session_id);
  // Ends the open tracks of every session, in every loaded site, that has sent nothing for
  // longer than the tracker's timeout (a robot that went silent without closing).
  void EndIdleTracks();
  // Stores and releases the sites unused for longer than release_idle_site_s.
  void ReleaseIdleSites();
  // Stores and releases the least recently used sites while the loaded maps take more
  // than memory_budget_bytes.
  void EnforceMemoryBudget();
  // What the loaded sites' maps take now.
  std::size_t LoadedMapBytes();

  // Names an object (SitePipeline::LabelObject), stores it and tells the watchers;
  // returns the object as it now is.
  absl::StatusOr<LearnedObject> LabelObject(const std::string& site_id, ObjectId id, const std::string& label);

  // Applies a person's answer (SitePipeline::AnswerQuestion), stores it and tells the
  // watchers; returns the events as the objects are after it.
  absl::StatusOr<std::vector<v1::ObjectEvent>> AnswerQuestion(const std::string& site_id, const std::string& question_id,
                                                              const std::string& answer);
  // Refines a site's objects with hindsight, stores the result and tells the watchers.
  struct Refined {
    RefineResult result;
    std::vector<v1::ObjectEvent> events;  // as the objects are after the refinement
    double cpu_seconds = 0.0;
  };
  absl::StatusOr<Refined> Refine(const std::string& site_id);
  // Refine for every loaded site idle for refine_idle_s since it last learned.
  void RefineIdleSites();

  // The site's object events, for WatchEvents.
  ObjectEventHub& events() { return events_; }

  // Runs `read` on the site's pipeline while no frame is being processed there.
  absl::Status ReadSite(const std::string& site_id,
                        const std::function<absl::Status(const storage::SiteRecord&,
                                                         const SitePipeline&)>& read);

  // Per session of the site, what is stored: the last sequence (FrameAccepted's
  // durable_sequence) and the frame a resuming robot replays from; NOT_FOUND for an
  // unknown site.
  absl::StatusOr<std::map<std::string, DurablePoint>> DurablePoints(const std::string& site_id);

  StorageHealth storage_health() const;

  // Stores what changed in one site, or in all.
  absl::Status Flush(const std::string& site_id);
  absl::Status FlushAll();

 private:
  // A site's slot, made on first use and loaded under its own lock: loading reads the
  // whole site from SQLite, and frames of other sites must not wait for it.
  struct Site {
    explicit Site(std::string id) : site_id(std::move(id)) {}
    const std::string site_id;
    std::mutex mutex;
    storage::SiteRecord record;                   // guarded by mutex; set once loaded
    std::unique_ptr<storage::SiteFile> file;      // guarded by mutex; open while loaded
    std::unique_ptr<SitePipeline> pipeline;       // guarded by mutex; null until loaded
    absl::Status load_error;                      // guarded by mutex: the last failed load
    double load_failed_at = 0.0;                  // guarded by mutex
    std::map<std::string, DurablePoint> durable;  // guarded by mutex: session -> what is stored
    // Frames since the last store, by session; guarded by mutex.
    std::map<std::string, int> frames_since_flush;
    // Guarded by mutex: events of changes not stored yet, at most watch_queue + 1.
    std::vector<v1::ObjectEvent> unpublished;
    bool learner_dirty = false;                   // guarded by mutex: learned since stored
    bool learned_since_refined = false;           // guarded by mutex
    double last_frame_at = 0.0;                   // guarded by mutex: server clock
    bool deleted = false;                         // guarded by mutex
    bool released = false;                        // guarded by mutex: dropped from loaded_
    double last_used = 0.0;                       // guarded by mutex: server clock
    std::size_t map_bytes = 0;                    // guarded by mutex: MapMemoryBytes when last used
  };

  // The site, loaded; NOT_FOUND for an unknown one (which leaves no slot behind).
  absl::StatusOr<std::shared_ptr<Site>> Find(const std::string& site_id);
  // Reads the site's record, pipeline and sessions from storage into its slot.
  absl::Status LoadLocked(Site& site);
  // The loaded sites, for sweeps over all of them.
  std::vector<std::shared_ptr<Site>> LoadedSites();
  // Runs `body` on the site under its lock; NOT_FOUND for an unknown or deleted site.
  absl::Status WithSite(const std::string& site_id, const std::function<absl::Status(Site&)>& body);
  absl::Status FlushLocked(Site& site);
  // Refines what it learned if due, stores it and drops it from memory; false (and kept)
  // if it could not be stored.
  bool ReleaseLocked(Site& site);
  // Forgets the site's sessions beyond options_.sessions, in storage and in memory.
  absl::Status PruneSessionsLocked(Site& site);
  // A site's pipeline with everything stored of it: map, dictionaries, learner, objects.
  absl::StatusOr<std::unique_ptr<SitePipeline>> LoadPipeline(const storage::SiteRecord& record,
                                                           storage::SiteFile& file);
  // Stores what a processed frame (or ended session) changed when due, tells the
  // watchers, and says what is durable.
  IngestResult ConcludeLocked(Site& site, FrameResult frame, const std::string& session_id, bool counts_as_frame);
  // Object events wait for the store that holds what they tell of: a watcher never hears
  // of a change that a crash could take back. FlushLocked publishes them once stored.
  void HoldEventsLocked(Site& site, const std::vector<ObjectEvent>& events);
  // After a store (or one that found nothing to write): a new batch starts for every
  // session, and the held events are published.
  void EndBatchLocked(Site& site);
  // After a change people made (a name, an answer, a refinement): stores the site at once
  // (UNAVAILABLE saying `done` but not yet stored, when that fails) and tells the watchers.
  absl::Status StoreAndPublishLocked(Site& site, const std::vector<ObjectEvent>& events, absl::string_view done);
  absl::StatusOr<Refined> RefineLocked(Site& site);

  storage::SiteDirectory& directory_;
  const Options options_;
  ObjectEventHub events_;
  // Guards loaded_. Lock order: a site's mutex, then this one, never the other way round
  // (this one is only ever held briefly).
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Site>> loaded_;
  // Counts a storage write's outcome into storage_health_.
  void RecordStorageOutcome(const absl::Status& stored);
  mutable std::mutex health_mutex_;  // guards storage_health_; held only briefly
  StorageHealth storage_health_;
};

double UnixNow();

}  // namespace semap::server

#endif  // SEMAP_SERVER_SITE_REGISTRY_H_

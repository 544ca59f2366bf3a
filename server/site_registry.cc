#include "server/site_registry.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "core/sensors/frame_validation.h"
#include "server/object_conversions.h"

namespace semap::server {
namespace {
// A site released while a call waited for it is found again at most this often.
constexpr int kFindAttempts = 3;

// The name the learner's state is stored under: a site learned by another variant is
// refused at load rather than continued with other rules.
std::string LearnerName(const GraphClusterer::Options& options) {
  return options.consolidate ? "graph-consolidating" : "graph";
}

// The learner a stored name stands for, if this build knows it.
std::optional<GraphClusterer::Options> LearnerNamed(const std::string& name) {
  if (name == "graph") return GraphClusterer::Options{};
  if (name == "graph-consolidating") return GraphClusterer::Options::Consolidating();
  return std::nullopt;
}
}  // namespace

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

SiteRegistry::SiteRegistry(storage::SiteDirectory& directory, const Options& options)
    : directory_(directory), options_(options), events_(options.watch_queue) {}

absl::StatusOr<storage::SiteRecord> SiteRegistry::CreateSite(const std::string& site_id,
                                                             const std::string& display_name,
                                                             double resolution_m) {
  if (absl::Status valid = ValidateSiteId(site_id); !valid.ok()) return valid;
  if (resolution_m == 0.0) resolution_m = options_.pipeline.static_map.resolution_m;
  if (!(resolution_m >= 0.01 && resolution_m <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("resolution is ", resolution_m, "; it must be 0.01 to 1 metre (0 = default)"));
  }
  if (display_name.size() > 256) {
    return absl::InvalidArgumentError(
        absl::StrCat("display_name has ", display_name.size(), " characters; at most 256"));
  }
  storage::SiteRecord record{site_id, display_name, resolution_m, UnixNow()};
  if (absl::Status created = directory_.Create(record); !created.ok()) return created;
  return record;
}

absl::Status SiteRegistry::DeleteSite(const std::string& site_id) {
  // A slot, loaded or not, so that the file is removed under the site's lock and not the
  // registry's: other sites' frames go on meanwhile, this site's wait and then find it gone.
  std::shared_ptr<Site> site;
  {
    std::lock_guard<std::mutex> registry_lock(mutex_);
    auto it = loaded_.find(site_id);
    if (it == loaded_.end()) it = loaded_.emplace(site_id, std::make_shared<Site>(site_id)).first;
    site = it->second;
  }
  std::lock_guard<std::mutex> site_lock(site->mutex);
  // Stored first: should its file not be removed, the site is loaded again from it as it was.
  if (site->file) FlushLocked(*site).IgnoreError();
  site->file.reset();  // the file goes: no connection may stay open on it
  absl::Status removed = directory_.Delete(site_id);
  // Deleted (streams still holding it get NOT_FOUND), or released to be loaded afresh:
  // either way the slot is done with.
  (removed.ok() ? site->deleted : site->released) = true;
  std::lock_guard<std::mutex> registry_lock(mutex_);
  if (auto it = loaded_.find(site_id); it != loaded_.end() && it->second == site) loaded_.erase(it);
  return removed;
}

absl::StatusOr<std::vector<storage::SiteRecord>> SiteRegistry::ListSites() {
  return directory_.List();
}

absl::StatusOr<std::shared_ptr<SiteRegistry::Site>> SiteRegistry::Find(const std::string& site_id) {
  std::shared_ptr<Site> site;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = loaded_.find(site_id);
    if (it == loaded_.end()) {
      if (loaded_.size() >= options_.max_loaded_sites) {
        return absl::ResourceExhaustedError(absl::StrCat(
            "semap-server holds at most ", options_.max_loaded_sites, " sites in memory and all are in use; sites idle for ",
            options_.release_idle_site_s, " s are released"));
      }
      it = loaded_.emplace(site_id, std::make_shared<Site>(site_id)).first;
    }
    site = it->second;
  }
  std::lock_guard<std::mutex> lock(site->mutex);
  if (site->pipeline || site->deleted || site->released) return site;
  if (!site->load_error.ok() && UnixNow() - site->load_failed_at < options_.load_retry_s) return site->load_error;
  absl::Status loaded = LoadLocked(*site);
  if (loaded.ok()) return site;
  if (absl::IsNotFound(loaded)) {
    // Unknown ids leave nothing behind: a client cannot fill the registry with them.
    std::lock_guard<std::mutex> registry_lock(mutex_);
    if (auto it = loaded_.find(site_id); it != loaded_.end() && it->second == site) loaded_.erase(it);
  } else {
    std::cerr << "semap-server: loading site '" << site_id << "' failed (retried in " << options_.load_retry_s
              << " s): " << loaded << "\n";
    site->load_error = loaded;
    site->load_failed_at = UnixNow();
  }
  return loaded;
}

absl::Status SiteRegistry::LoadLocked(Site& site) {
  absl::StatusOr<std::unique_ptr<storage::SiteFile>> file = directory_.OpenSite(site.site_id);
  if (!file.ok()) {
    if (absl::IsNotFound(file.status())) {
      return absl::NotFoundError(
          absl::StrCat("site '", site.site_id, "' does not exist; create it with Maps.CreateMap"));
    }
    return file.status();
  }
  absl::StatusOr<std::unique_ptr<SitePipeline>> pipeline = LoadPipeline((*file)->record, **file);
  if (!pipeline.ok()) return pipeline.status();
  absl::StatusOr<std::vector<SessionRecord>> sessions = (*file)->sites.Sessions(site.site_id);
  if (!sessions.ok()) return sessions.status();
  for (const SessionRecord& session : *sessions) {
    (*pipeline)->RestoreSession(session);
    site.durable[session.session_id] = DurablePoint::Of(session);
  }
  site.record = (*file)->record;
  site.file = std::move(*file);
  site.pipeline = std::move(*pipeline);
  site.load_error = absl::OkStatus();
  site.map_bytes = site.pipeline->MapMemoryBytes();
  PruneSessionsLocked(site).IgnoreError();  // logged and counted; the site is usable all the same
  return absl::OkStatus();
}

std::vector<std::shared_ptr<SiteRegistry::Site>> SiteRegistry::LoadedSites() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<Site>> sites;
  for (const auto& [id, site] : loaded_) sites.push_back(site);
  return sites;
}

absl::StatusOr<std::unique_ptr<SitePipeline>> SiteRegistry::LoadPipeline(const storage::SiteRecord& record,
                                                                          storage::SiteFile& file) {
  const std::string& site_id = record.site_id;
  absl::StatusOr<storage::LearnerRepository::Loaded> learner = file.learner.Load(site_id);
  if (!learner.ok()) return learner.status();
  SitePipeline::Options pipeline_options = options_.pipeline;
  pipeline_options.static_map.resolution_m = record.resolution_m;
  // A site goes on learning with the learner it was learned with: its memory holds that
  // learner's clusters and edge weights.
  if (!learner->clusterer.empty()) {
    std::optional<GraphClusterer::Options> stored = LearnerNamed(learner->clusterer);
    if (!stored) {
      return absl::FailedPreconditionError(
          absl::StrCat("site '", site_id, "' was learned by '", learner->clusterer, "', which this build does not know"));
    }
    pipeline_options.learner = *stored;
  }
  auto pipeline = std::make_unique<SitePipeline>(site_id, pipeline_options);
  if (absl::Status loaded = file.tiles.LoadTiles(site_id, pipeline->mutable_grid()); !loaded.ok()) return loaded;
  absl::StatusOr<std::vector<OnlineDictionary>> dictionaries = file.dictionaries.Load(site_id);
  if (!dictionaries.ok()) return dictionaries.status();
  for (OnlineDictionary& d : *dictionaries) {
    if (absl::Status restored = pipeline->RestoreDictionary(std::move(d)); !restored.ok()) {
      return absl::FailedPreconditionError(absl::StrCat("site '", site_id, "': ", restored.message()));
    }
  }
  pipeline->RestoreLearner(std::move(learner->memory));
  if (absl::Status objects = file.objects.Load(site_id, pipeline->mutable_objects()); !objects.ok()) return objects;
  pipeline->mutable_objects().RebuildIndex(pipeline->learner_memory());
  return pipeline;
}

absl::StatusOr<IngestResult> SiteRegistry::Ingest(const SensorFrame& frame) {
  if (absl::Status valid = ValidateSiteId(frame.site_id); !valid.ok()) return valid;
  IngestResult ingested;
  absl::Status status = WithSite(frame.site_id, [&](Site& site) {
    absl::StatusOr<FrameResult> result = site.pipeline->ProcessFrame(frame, UnixNow());
    if (!result.ok()) return result.status();
    ingested = ConcludeLocked(site, std::move(*result), frame.session_id, /*counts_as_frame=*/true);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return ingested;
}

namespace {

// The object events a frame's learning and look-around made.
std::vector<ObjectEvent> FrameEvents(const FrameResult& frame) {
  std::vector<ObjectEvent> events;
  for (const LearnedTrack& learned : frame.learned) {
    events.insert(events.end(), learned.object.events.begin(), learned.object.events.end());
  }
  events.insert(events.end(), frame.object_events.begin(), frame.object_events.end());
  return events;
}

}  // namespace

IngestResult SiteRegistry::ConcludeLocked(Site& site, FrameResult frame, const std::string& session_id,
                                          bool counts_as_frame) {
  if (!frame.learned.empty()) site.learner_dirty = site.learned_since_refined = true;
  int session_frames = 0;  // since the last store
  if (counts_as_frame) {
    session_frames = ++site.frames_since_flush[session_id];
    site.last_frame_at = UnixNow();
    site.map_bytes = site.pipeline->MapMemoryBytes();
  }
  HoldEventsLocked(site, FrameEvents(frame));
  // A frame's learning step and object changes are stored with its batch: one transaction
  // holds the learner, the objects and the sessions, so what is durable is consistent at
  // every store (thesis 6.3.3: learning is not idempotent, and a step is durable exactly
  // when the frame that made it is), and the site's other robots are not held for a sync
  // at each step. What changes outside a frame (a stream's end, the idle sweep ending
  // tracks) is stored at once: no batch of the session may follow.
  const bool changed_outside_a_frame =
      !counts_as_frame && (site.learner_dirty || !site.pipeline->objects().dirty().empty() ||
                           site.pipeline->HasDirtySessions());
  IngestResult ingested;
  if (session_frames >= options_.flush_every_frames || changed_outside_a_frame) {
    if (absl::Status flushed = FlushLocked(site); !flushed.ok()) {
      // The frame is applied in memory and stays dirty, so the next flush retries it; the
      // robot sees durable_sequence stand still meanwhile, and is told.
      std::cerr << "semap-server: storing site '" << site.site_id << "' failed: " << flushed << "\n";
      ingested.storage = flushed;
    }
  }
  const ObjectMemory& objects = site.pipeline->objects();
  for (const LearnedTrack& learned : frame.learned) {
    if (const LearnedObject* o = objects.Find(learned.object.object)) ingested.labels[o->id] = o->label;
  }
  for (const ProvisionalRecognition& p : frame.provisional) {
    if (const LearnedObject* o = objects.Find(p.object)) ingested.labels[o->id] = o->label;
  }
  ingested.frame = std::move(frame);
  ingested.durable = site.durable[session_id];
  return ingested;
}

absl::Status SiteRegistry::StoreAndPublishLocked(Site& site, const std::vector<ObjectEvent>& events,
                                                 absl::string_view done) {
  if (site.pipeline->TakeLearnerChanged()) site.learner_dirty = true;
  HoldEventsLocked(site, events);
  if (absl::Status stored = FlushLocked(site); !stored.ok()) {
    return absl::UnavailableError(
        absl::StrCat(done, " but not yet stored (", stored.message(), "); it is retried with the site's next store"));
  }
  return absl::OkStatus();
}

void SiteRegistry::HoldEventsLocked(Site& site, const std::vector<ObjectEvent>& events) {
  if (events.empty() || !events_.HasWatchers(site.site_id)) return;
  // More than a watcher's queue cannot reach any watcher whole: published together they
  // overflow each of them (RESOURCE_EXHAUSTED), so one event past the bound is all that
  // is kept, and the rest of a long storage failure costs no memory.
  for (v1::ObjectEvent& e : ToProto(events, site.pipeline->objects())) {
    if (site.unpublished.size() > options_.watch_queue) break;
    site.unpublished.push_back(std::move(e));
  }
}

void SiteRegistry::EndBatchLocked(Site& site) {
  site.frames_since_flush.clear();
  if (site.unpublished.empty()) return;
  events_.Publish(site.site_id, site.unpublished);  // what they tell of is stored
  site.unpublished.clear();
}

absl::Status SiteRegistry::WithSite(const std::string& site_id, const std::function<absl::Status(Site&)>& body) {
  // A site released (ReleaseIdleSites) between finding and locking it is found again:
  // loaded afresh from what it stored.
  for (int attempt = 0; attempt < kFindAttempts; ++attempt) {
    absl::StatusOr<std::shared_ptr<Site>> found = Find(site_id);
    if (!found.ok()) return found.status();
    Site& site = **found;
    std::lock_guard<std::mutex> lock(site.mutex);
    if (site.released) continue;
    if (site.deleted) return absl::NotFoundError(absl::StrCat("site '", site_id, "' was deleted"));
    site.last_used = UnixNow();
    return body(site);
  }
  return absl::UnavailableError(absl::StrCat("site '", site_id, "' was released while in use; try again"));
}

absl::StatusOr<IngestResult> SiteRegistry::EndSessionTracks(const std::string& site_id,
                                                            const std::string& session_id) {
  IngestResult result;
  absl::Status status = WithSite(site_id, [&](Site& site) {
    FrameResult ended = site.pipeline->EndSessionTracks(session_id, UnixNow());
    result = ConcludeLocked(site, std::move(ended), session_id, /*counts_as_frame=*/false);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return result;
}

void SiteRegistry::EndIdleTracks() {
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (site->deleted || !site->pipeline) continue;
    for (auto& [session_id, ended] : site->pipeline->EndIdleSessionTracks(UnixNow())) {
      ConcludeLocked(*site, std::move(ended), session_id, /*counts_as_frame=*/false);
    }
  }
}

absl::StatusOr<LearnedObject> SiteRegistry::LabelObject(const std::string& site_id, ObjectId id,
                                                        const std::string& label) {
  LearnedObject labelled;
  absl::Status status = WithSite(site_id, [&](Site& site) -> absl::Status {
    absl::StatusOr<std::vector<ObjectEvent>> events = site.pipeline->LabelObject(id, label, UnixNow());
    if (!events.ok()) return events.status();
    if (absl::Status s = StoreAndPublishLocked(site, *events, "the name is given"); !s.ok()) return s;
    labelled = *site.pipeline->objects().Find(id);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return labelled;
}

namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

absl::StatusOr<SiteRegistry::Refined> SiteRegistry::RefineLocked(Site& site) {
  Refined refined;
  const double started = ThreadCpuSeconds();
  refined.result = site.pipeline->Refine(UnixNow());
  refined.cpu_seconds = ThreadCpuSeconds() - started;
  site.learned_since_refined = false;
  if (absl::Status s = StoreAndPublishLocked(site, refined.result.events, "the refinement is made"); !s.ok()) return s;
  refined.events = ToProto(refined.result.events, site.pipeline->objects());
  return refined;
}

absl::StatusOr<SiteRegistry::Refined> SiteRegistry::Refine(const std::string& site_id) {
  Refined refined;
  absl::Status status = WithSite(site_id, [&](Site& site) -> absl::Status {
    absl::StatusOr<Refined> made = RefineLocked(site);
    if (!made.ok()) return made.status();
    refined = std::move(*made);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return refined;
}

void SiteRegistry::RefineIdleSites() {
  if (options_.refine_idle_s <= 0) return;
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (site->deleted || !site->pipeline || !site->learned_since_refined ||
        UnixNow() - site->last_frame_at < options_.refine_idle_s) {
      continue;
    }
    absl::StatusOr<Refined> refined = RefineLocked(*site);
    if (!refined.ok()) {
      std::cerr << "semap-server: refining site '" << site->site_id << "' failed: " << refined.status() << "\n";
      continue;
    }
    std::cout << "semap-server: refined site '" << site->site_id << "' over " << refined->result.observations
              << " observations: " << refined->result.parts_split_off << " objects split off, "
              << refined->result.merges << " merged (" << refined->cpu_seconds << " s)" << std::endl;
  }
}

absl::StatusOr<std::vector<v1::ObjectEvent>> SiteRegistry::AnswerQuestion(const std::string& site_id,
                                                                          const std::string& question_id,
                                                                          const std::string& answer) {
  std::vector<v1::ObjectEvent> answered;
  absl::Status status = WithSite(site_id, [&](Site& site) -> absl::Status {
    absl::StatusOr<std::vector<ObjectEvent>> events = site.pipeline->AnswerQuestion(question_id, answer, UnixNow());
    if (!events.ok()) return events.status();
    if (absl::Status s = StoreAndPublishLocked(site, *events, "the answer is taken"); !s.ok()) return s;
    answered = ToProto(*events, site.pipeline->objects());
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return answered;
}

absl::Status SiteRegistry::ReadSite(
    const std::string& site_id,
    const std::function<absl::Status(const storage::SiteRecord&, const SitePipeline&)>& read) {
  return WithSite(site_id, [&](Site& site) { return read(site.record, *site.pipeline); });
}

void SiteRegistry::RecordStorageOutcome(const absl::Status& stored) {
  std::lock_guard<std::mutex> lock(health_mutex_);
  if (stored.ok()) {
    storage_health_.failures_in_a_row = 0;
  } else {
    ++storage_health_.failures;
    ++storage_health_.failures_in_a_row;
    storage_health_.last_error = stored.ToString();
  }
  storage_health_.healthy =
      storage_health_.failures_in_a_row < static_cast<uint64_t>(std::max(1, options_.unhealthy_after_storage_failures));
}

SiteRegistry::StorageHealth SiteRegistry::storage_health() const {
  std::lock_guard<std::mutex> lock(health_mutex_);
  return storage_health_;
}

absl::Status SiteRegistry::FlushLocked(Site& site) {
  if (site.deleted || site.released || !site.pipeline || !site.file) return absl::OkStatus();  // nothing loaded to store
  OccupancyGrid& grid = site.pipeline->mutable_grid();
  const std::vector<OccupancyGrid::TileKey> tiles = grid.DirtyTiles();
  const std::vector<SessionRecord> sessions = site.pipeline->DirtySessions();
  const std::vector<OnlineDictionary*> dictionaries = site.pipeline->dictionaries();
  bool new_words = false;
  for (const OnlineDictionary* d : dictionaries) new_words |= d->first_unstored() < static_cast<int32_t>(d->size());
  ObjectMemory& objects = site.pipeline->mutable_objects();
  if (tiles.empty() && sessions.empty() && !new_words && !site.learner_dirty && objects.dirty().empty()) {
    EndBatchLocked(site);  // replayed frames change nothing: their batch is done
    return absl::OkStatus();
  }
  const std::string& site_id = site.site_id;
  storage::SiteFile& file = *site.file;
  absl::Status stored = file.db->WriteTransaction([&]() -> absl::Status {
    if (absl::Status s = file.tiles.SaveTiles(site_id, grid, tiles, UnixNow()); !s.ok()) return s;
    for (const OnlineDictionary* d : dictionaries) {
      if (absl::Status s = file.dictionaries.Save(site_id, *d); !s.ok()) return s;
    }
    if (site.learner_dirty) {
      if (absl::Status s = file.learner.Save(site_id, LearnerName(site.pipeline->learner_options()),
                                                 site.pipeline->learner_memory(), UnixNow()); !s.ok()) {
        return s;
      }
    }
    if (absl::Status s = file.objects.Save(site_id, objects); !s.ok()) return s;
    return file.sites.SaveSessions(site_id, sessions);
  });
  RecordStorageOutcome(stored);
  if (!stored.ok()) return stored;
  objects.ClearDirty();
  for (OnlineDictionary* d : dictionaries) d->MarkStored();
  site.learner_dirty = false;
  grid.ClearDirtyTiles();
  site.pipeline->ClearDirtySessions();
  for (const SessionRecord& session : sessions) site.durable[session.session_id] = DurablePoint::Of(session);
  EndBatchLocked(site);
  // A site fed by ever new session ids forgets the oldest as it goes, not only at load.
  if (site.pipeline->sessions().size() > options_.sessions.max_count) PruneSessionsLocked(site).IgnoreError();
  return absl::OkStatus();
}

absl::StatusOr<std::map<std::string, DurablePoint>> SiteRegistry::DurablePoints(const std::string& site_id) {
  std::map<std::string, DurablePoint> durable;
  absl::Status status = WithSite(site_id, [&](Site& site) {
    durable = site.durable;
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return durable;
}

absl::Status SiteRegistry::Flush(const std::string& site_id) {
  std::shared_ptr<Site> site;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = loaded_.find(site_id);
    if (it == loaded_.end()) return absl::OkStatus();  // nothing loaded, nothing changed
    site = it->second;
  }
  std::lock_guard<std::mutex> lock(site->mutex);
  return FlushLocked(*site);
}

absl::Status SiteRegistry::FlushAll() {
  absl::Status first_error;
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (absl::Status s = FlushLocked(*site); !s.ok() && first_error.ok()) first_error = s;
  }
  return first_error;
}

}  // namespace semap::server

// SiteRegistry's upkeep: what leaves memory (idle sites, sites beyond the memory budget)
// and what is forgotten (old sessions).

#include <algorithm>
#include <iostream>

#include "server/site_registry.h"

namespace semap::server {

bool SiteRegistry::ReleaseLocked(Site& site) {
  // What it learned is refined before it goes, however long --refine-idle is: the flag
  // saying so is not stored.
  if (options_.refine_idle_s > 0 && site.learned_since_refined) RefineLocked(site).IgnoreError();
  if (!FlushLocked(site).ok()) return false;  // kept until what it holds is stored
  site.released = true;
  site.file.reset();  // a released site holds no connection (nor its three file descriptors)
  std::lock_guard<std::mutex> registry_lock(mutex_);
  if (auto it = loaded_.find(site.site_id); it != loaded_.end() && it->second.get() == &site) {
    loaded_.erase(it);
  }
  return true;
}

void SiteRegistry::ReleaseIdleSites() {
  const double now = UnixNow();
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (!site->pipeline || site->deleted || now - site->last_used < options_.release_idle_site_s) continue;
    ReleaseLocked(*site);
  }
}

std::size_t SiteRegistry::LoadedMapBytes() {
  std::size_t total = 0;
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (site->pipeline && !site->deleted) total += site->map_bytes;
  }
  return total;
}

void SiteRegistry::EnforceMemoryBudget() {
  if (options_.memory_budget_bytes == 0) return;
  struct Use {
    std::shared_ptr<Site> site;
    double last_used;
    std::size_t bytes;
  };
  std::vector<Use> uses;
  std::size_t total = 0;
  for (const std::shared_ptr<Site>& site : LoadedSites()) {
    std::lock_guard<std::mutex> lock(site->mutex);
    if (!site->pipeline || site->deleted) continue;
    uses.push_back({site, site->last_used, site->map_bytes});
    total += site->map_bytes;
  }
  if (total <= options_.memory_budget_bytes || uses.size() < 2) return;
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) { return a.last_used < b.last_used; });
  uses.pop_back();  // the site used last stays, however large: releasing it would only reload it
  for (const Use& use : uses) {
    if (total <= options_.memory_budget_bytes) return;
    std::lock_guard<std::mutex> lock(use.site->mutex);
    if (!use.site->pipeline || use.site->deleted || use.site->released) continue;
    // Tracks still open would be lost with the pipeline: such a site waits until its
    // robots' tracks end (at their streams' end, or the idle sweeper's).
    if (use.site->pipeline->HasOpenTracks()) continue;
    const std::size_t bytes = use.site->map_bytes;
    if (ReleaseLocked(*use.site)) {
      total -= std::min(total, bytes);
      std::cerr << "semap-server: released site '" << use.site->site_id << "' (its map "
                << static_cast<double>(bytes) / (1 << 20) << " MiB) to keep the loaded maps within --memory-budget-mb\n";
    }
  }
}

absl::Status SiteRegistry::PruneSessionsLocked(Site& site) {
  const std::vector<std::string> forget =
      SessionsToForget(site.pipeline->sessions(), site.pipeline->SessionsWithState(), options_.sessions, UnixNow());
  if (forget.empty()) return absl::OkStatus();
  absl::Status erased = site.file->sites.DeleteSessions(site.site_id, forget);
  RecordStorageOutcome(erased);
  if (!erased.ok()) {
    std::cerr << "semap-server: forgetting " << forget.size() << " old sessions of site '" << site.site_id
              << "' failed: " << erased << "\n";
    return erased;
  }
  site.pipeline->ForgetSessions(forget);
  for (const std::string& id : forget) site.durable.erase(id);
  return absl::OkStatus();
}

}  // namespace semap::server

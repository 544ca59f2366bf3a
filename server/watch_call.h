#ifndef SEMAP_SERVER_WATCH_CALL_H_
#define SEMAP_SERVER_WATCH_CALL_H_

#include <atomic>

#include <grpcpp/server_context.h>
#include <grpcpp/support/server_callback.h>

#include "core/concurrency/work_pool.h"
#include "semap/v1/objects.pb.h"
#include "server/site_registry.h"
#include "server/stream_roster.h"

namespace semap::server {

// What a WatchEvents call needs of the server.
struct WatchShared {
  SiteRegistry& registry;
  const std::atomic<bool>& stopping;
  StreamRoster& watchers;
  WorkPool& pool;  // loads the site off gRPC's threads
};

// Objects.WatchEvents on gRPC's callback API, already authorised and checked: the site's
// object events once stored, each written once the last one is taken. A watcher that
// falls more than the hub's queue behind ends RESOURCE_EXHAUSTED; one that stops reading
// holds no thread, and its stalled write is cancelled after the roster's idle time.
grpc::ServerWriteReactor<v1::ObjectEvent>* StartWatch(const WatchShared& shared, grpc::CallbackServerContext* context,
                                                      const std::string& site_id);

}  // namespace semap::server

#endif  // SEMAP_SERVER_WATCH_CALL_H_

// semap-server: the semantic map service.

#include <signal.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/impl/server_builder_option.h>
#include <grpcpp/server.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/server_builder.h>

#include "absl/strings/str_cat.h"

#include "server/access_policy.h"
#include "server/ingest_service.h"
#include "server/maps_service.h"
#include "server/objects_service.h"
#include "server/server_options.h"
#include "server/site_registry.h"
#include "server/stream_roster.h"
#include "core/concurrency/work_pool.h"
#include "storage/single_file_import.h"
#include "storage/site_directory.h"

namespace {

using semap::server::ServerOptions;

// How often sessions are checked for having gone silent with tracks open.
constexpr std::chrono::milliseconds kIdleSweepPeriod{500};
// A peer that does not answer a ping within 20 s of a minute's silence is gone.
constexpr int kKeepaliveTimeMs = 60000;
constexpr int kKeepaliveTimeoutMs = 20000;
constexpr int kMaxConnectionIdleMs = 10 * 60 * 1000;
// What one stream may have in flight towards the server beyond the frame in hand: HTTP/2's
// window, held fixed (no BDP probing, which grows it to megabytes a stream), so that a
// robot sending faster than it is served waits in its own memory, not the server's. At
// 256 KiB a 40 Hz laser (4 KB a frame) or a 2 Hz RGB-D camera (1.5 MB) still streams at
// full rate over a round trip of 10 ms.
constexpr int kStreamWindowBytes = 256 * 1024;
// The synchronous server's threads serve only the short calls: streams and watchers are
// on the callback API and hold none.
constexpr int kThreadsForShortCalls = 16;

// The address clients should dial: the host part of --listen with the port actually bound.
std::string BoundAddress(const std::string& listen, int port) {
  return listen.substr(0, listen.rfind(':')) + ":" + std::to_string(port);
}

bool WriteReadyFile(const std::string& path, const std::string& address) {
  // Written whole and renamed into place so a watcher never reads half an address.
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << address << "\n";
    if (!out) return false;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  return !error;
}

absl::StatusOr<std::string> ReadPem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, " cannot be read"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// TLS when a certificate and key are given; plain TCP otherwise.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const ServerOptions& options) {
  if (options.tls_cert.empty()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert = ReadPem(options.tls_cert), key = ReadPem(options.tls_key);
  if (!cert.ok()) return cert.status();
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  return grpc::SslServerCredentials(ssl);
}

// Beyond loopback anyone on the network can reach the port: without TLS and tokens that
// needs saying so.
absl::Status CheckExposure(const ServerOptions& options, const semap::server::CallAuthoriser& auth) {
  if (semap::server::IsLoopback(options.listen)) return absl::OkStatus();
  const bool protected_ = !options.tls_cert.empty() && auth.enabled();
  if (protected_) return absl::OkStatus();
  if (!options.allow_insecure_remote) {
    return absl::FailedPreconditionError(absl::StrCat(
        "listening on ", options.listen, " (beyond loopback) needs --tls-cert, --tls-key and --tokens; "
        "--allow-insecure-remote on serves it unprotected"));
  }
  std::cerr << "semap-server: WARNING: serving " << options.listen << " beyond loopback without "
            << (options.tls_cert.empty() ? "TLS" : "tokens") << ": anyone who reaches the port can "
            << (auth.enabled() ? "read the traffic" : "change or delete every map") << "\n";
  return absl::OkStatus();
}

absl::StatusOr<semap::server::CallAuthoriser> Authoriser(const ServerOptions& options) {
  if (options.tokens_file.empty()) return semap::server::CallAuthoriser();
  return semap::server::CallAuthoriser::FromFile(options.tokens_file);
}

semap::server::SiteRegistry::Options RegistryOptions(const ServerOptions& options, semap::WorkPool& pool) {
  semap::server::SiteRegistry::Options registry_options;
  registry_options.flush_every_frames = options.flush_every_frames;
  registry_options.watch_queue = static_cast<std::size_t>(options.watch_queue);
  registry_options.pipeline.objects = options.objects;
  registry_options.pipeline.learner = options.learner;
  registry_options.pipeline.refine = options.refine;
  registry_options.refine_idle_s = options.refine_idle_s;
  registry_options.pipeline.match_defining_scans = options.match_defining_scans;
  registry_options.pipeline.rgbd_rate_hz = options.rgbd_rate_hz;
  registry_options.pipeline.rgbd.pool = &pool;
  registry_options.pipeline.rgbd.describe_when_full = options.rgbd_wait_when_busy;
  registry_options.memory_budget_bytes = static_cast<std::size_t>(options.memory_budget_mb) << 20;
  registry_options.sessions.max_age_s = options.session_max_age_days * 24 * 3600.0;
  registry_options.sessions.max_count = static_cast<std::size_t>(options.max_sessions_per_site);
  registry_options.pipeline.static_map.max_side_m = options.max_map_side_m;
  registry_options.pipeline.static_map.mapping_range_m = options.mapping_range_m;
  return registry_options;
}

// Dead peers are found by keepalive pings, idle connections closed, each stream's window
// fixed, and the synchronous server's threads bounded.
void ConfigureConnections(grpc::ServerBuilder& builder) {
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, kKeepaliveTimeMs);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, kKeepaliveTimeoutMs);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, kMaxConnectionIdleMs);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, kStreamWindowBytes);
  grpc::ResourceQuota quota("semap-server");
  quota.SetMaxThreads(kThreadsForShortCalls);
  builder.SetResourceQuota(quota);
}

semap::server::StreamRoster::Options RosterOptions(const ServerOptions& options, bool watchers) {
  semap::server::StreamRoster::Options roster;
  roster.max = static_cast<std::size_t>(watchers ? options.max_watchers : options.max_streams);
  roster.idle_s = options.stream_idle_s;
  roster.yield_after_s = options.yield_silent_s;
  roster.what = watchers ? "watchers" : "streams";
  roster.flag = watchers ? "--max-watchers" : "--max-streams";
  return roster;
}

// Serves until SIGINT or SIGTERM; 2 if it cannot start.
// Linking gRPC's reflection library registers its plugin with every server builder (a
// static initialiser), so turning it off means taking the plugin out again.
class WithoutReflection final : public grpc::ServerBuilderOption {
 public:
  void UpdateArguments(grpc::ChannelArguments*) override {}
  void UpdatePlugins(std::vector<std::unique_ptr<grpc::ServerBuilderPlugin>>* plugins) override {
    std::erase_if(*plugins, [](const std::unique_ptr<grpc::ServerBuilderPlugin>& plugin) {
      return dynamic_cast<grpc::reflection::ProtoServerReflectionPlugin*>(plugin.get()) != nullptr;
    });
  }
};

int Run(const ServerOptions& options, const semap::server::CallAuthoriser& auth,
        const std::shared_ptr<grpc::ServerCredentials>& credentials, semap::server::SiteRegistry& registry,
        semap::WorkPool& pool) {
  std::atomic<bool> stopping{false};
  semap::SerialQueues site_queues(pool, static_cast<std::size_t>(options.site_queue));
  semap::server::StreamRoster streams(RosterOptions(options, false));
  semap::server::StreamRoster watchers(RosterOptions(options, true));
  semap::server::IngestService ingest({registry, stopping, auth, streams, pool, site_queues});
  semap::server::MapsService::Options maps_options;
  maps_options.max_response_cells = options.max_map_cells;
  semap::server::MapsService maps(registry, maps_options, auth);
  semap::server::ObjectsService objects({registry, stopping, watchers, pool}, auth, options.looks);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  if (!options.reflection) builder.SetOption(std::make_unique<WithoutReflection>());
  int port = 0;
  builder.AddListeningPort(options.listen, credentials, &port);
  builder.SetMaxReceiveMessageSize(options.max_message_mb * 1024 * 1024);
  ConfigureConnections(builder);
  builder.RegisterService(&ingest);
  builder.RegisterService(&maps);
  builder.RegisterService(&objects);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::cerr << "semap-server: cannot listen on " << options.listen << "\n";
    return 2;
  }
  const std::string address = BoundAddress(options.listen, port);
  std::cout << "semap-server: listening on " << address << (options.tls_cert.empty() ? "" : " (TLS)")
            << (auth.enabled() ? ", tokens required" : "") << ", data directory " << options.data_dir << std::endl;
  if (!options.ready_file.empty() && !WriteReadyFile(options.ready_file, address)) {
    std::cerr << "semap-server: cannot write ready file " << options.ready_file << "\n";
    server->Shutdown();
    return 2;
  }

  // Robots that go silent without closing their stream still have their tracks ended and
  // learned once the tracker's timeout has passed.
  std::thread idle_sweeper([&] {
    while (!stopping) {
      std::this_thread::sleep_for(kIdleSweepPeriod);
      registry.EndIdleTracks();
      registry.RefineIdleSites();
      registry.ReleaseIdleSites();
      registry.EnforceMemoryBudget();
      const double now = semap::server::SteadySeconds();
      streams.EndIdle(now);
      watchers.EndIdle(now);
      // A server that cannot store what it is sent says so to load balancers and robots.
      server->GetHealthCheckService()->SetServingStatus(registry.storage_health().healthy);
    }
  });

  // Signals were blocked in every thread before gRPC started its own, so they arrive here.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  int received = 0;
  sigwait(&signals, &received);
  std::cout << "semap-server: " << (received == SIGINT ? "SIGINT" : "SIGTERM")
            << " received, shutting down" << std::endl;

  stopping = true;
  server->GetHealthCheckService()->Shutdown();  // health now answers NOT_SERVING
  // Streams end at once, each after the frame in hand (its robot resumes elsewhere or
  // later); what they fed is stored before their calls end.
  streams.EndAll(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                              "semap-server is shutting down; reconnect and resume after durable_sequence"));
  watchers.EndAll(grpc::Status(grpc::StatusCode::UNAVAILABLE, "semap-server is shutting down"));
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(options.shutdown_grace_ms));
  server->Wait();
  idle_sweeper.join();
  return 0;
}


// The data directory, with the single-file database of --db imported into it first if
// that was not done before.
absl::StatusOr<std::unique_ptr<semap::storage::SiteDirectory>> OpenDataDirectory(const ServerOptions& options) {
  semap::storage::SiteDirectory::Options storing;
  storing.database.sync_every_commit = options.sync_every_commit;
  absl::StatusOr<std::unique_ptr<semap::storage::SiteDirectory>> directory =
      semap::storage::SiteDirectory::Open(options.data_dir, storing);
  if (!directory.ok() || options.import_db.empty()) return directory;
  std::cout << "semap-server: importing " << options.import_db << " into " << options.data_dir << std::endl;
  absl::StatusOr<semap::storage::ImportReport> imported =
      semap::storage::ImportSingleFile(options.import_db, **directory, [](const std::string& line) {
        std::cout << "semap-server: imported " << line << std::endl;
      });
  if (!imported.ok()) {
    return absl::Status(imported.status().code(), absl::StrCat("cannot import --db ", options.import_db, ": ",
                                                               imported.status().message()));
  }
  if (imported->already_imported) {
    std::cout << "semap-server: " << options.import_db << " was imported into " << options.data_dir
              << " before; --db can be left out" << std::endl;
  } else {
    std::cout << "semap-server: imported " << imported->sites_copied.size() + imported->sites_already_there.size()
              << " sites, " << imported->rows << " rows; every row of " << options.import_db
              << " is in a site's file, and the file itself is left as it was" << std::endl;
  }
  return directory;
}

// Each loaded site holds its file open (three descriptors with its write-ahead log), so
// the server may use as many descriptors as the system lets it, not the shell's default.
void RaiseOpenFileLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= limit.rlim_max) return;
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_NOFILE, &limit);
}

int Serve(const ServerOptions& options) {
  absl::StatusOr<semap::server::CallAuthoriser> auth = Authoriser(options);
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = Credentials(options);
  absl::Status security = !auth.ok() ? auth.status() : !credentials.ok() ? credentials.status() : CheckExposure(options, *auth);
  if (!security.ok()) {
    std::cerr << "semap-server: " << security.message() << "\n";
    return 2;
  }
  absl::StatusOr<std::unique_ptr<semap::storage::SiteDirectory>> directory = OpenDataDirectory(options);
  if (!directory.ok()) {
    std::cerr << "semap-server: " << directory.status() << "\n";
    return 2;
  }
  RaiseOpenFileLimit();
  auto pool = std::make_unique<semap::WorkPool>(options.workers > 0 ? options.workers
                                                                     : static_cast<int>(std::thread::hardware_concurrency()));
  auto registry = std::make_unique<semap::server::SiteRegistry>(**directory, RegistryOptions(options, *pool));
  const int served = Run(options, *auth, *credentials, *registry, *pool);
  pool.reset();  // runs what is left (a watcher's last step may still read the registry)
  if (served != 0) return served;
  int exit_code = 0;
  if (absl::Status flushed = registry->FlushAll(); !flushed.ok()) {
    std::cerr << "semap-server: storing the last changes failed: " << flushed << "\n";
    exit_code = 1;
  }
  registry.reset();  // closes the sites' files (and checkpoints their WALs) before saying so
  directory->reset();
  std::cout << "semap-server: stopped, data directory closed" << std::endl;
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::StatusOr<ServerOptions> options =
      semap::server::ParseServerOptions(std::vector<std::string>(argv + 1, argv + argc));
  if (!options.ok()) {
    std::cerr << "semap-server: " << options.status().message() << "\n";
    return 2;
  }
  if (options->help) {
    std::cout << semap::server::ServerUsage();
    return 0;
  }
  return Serve(*options);
}

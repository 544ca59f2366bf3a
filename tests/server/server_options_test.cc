#include "server/server_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace semap::server {
namespace {

using ::testing::HasSubstr;

TEST(ServerOptions, DefaultsAreTheDocumentedOnes) {
  absl::StatusOr<ServerOptions> options = ParseServerOptions({});
  ASSERT_TRUE(options.ok());
  EXPECT_EQ(options->data_dir, "./semap-data");
  EXPECT_EQ(options->import_db, "");
  EXPECT_EQ(options->listen, "127.0.0.1:50051");
  EXPECT_EQ(options->flush_every_frames, 20);
  EXPECT_THAT(ServerUsage(), HasSubstr("[./semap-data]"));
  EXPECT_THAT(ServerUsage(), HasSubstr("[127.0.0.1:50051]"));
}

TEST(ServerOptions, FlagsTakeSpaceOrEqualsSeparatedValues) {
  absl::StatusOr<ServerOptions> options =
      ParseServerOptions({"--data-dir", "/tmp/x", "--db=/tmp/x.db", "--listen=0.0.0.0:7000", "--flush-every", "5"});
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->data_dir, "/tmp/x");
  EXPECT_EQ(options->import_db, "/tmp/x.db");
  EXPECT_EQ(options->listen, "0.0.0.0:7000");
  EXPECT_EQ(options->flush_every_frames, 5);
}

TEST(ServerOptions, AConfigFileIsReadAndCommandLineFlagsOverrideIt) {
  testing::TempDir dir;
  testing::WriteFileBytes(dir.File("semap.conf"),
                          "# semap-server configuration\n"
                          "data-dir = /var/lib/semap/data\n"
                          "listen = 0.0.0.0:50051   # all interfaces\n"
                          "\n"
                          "flush-every = 40\n");
  absl::StatusOr<ServerOptions> options =
      ParseServerOptions({"--config", dir.File("semap.conf"), "--flush-every", "3"});
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->data_dir, "/var/lib/semap/data");
  EXPECT_EQ(options->listen, "0.0.0.0:50051");
  EXPECT_EQ(options->flush_every_frames, 3);
}

TEST(ServerOptions, CommitsAreSyncedUnlessToldOtherwise) {
  EXPECT_TRUE(ParseServerOptions({})->sync_every_commit);
  EXPECT_FALSE(ParseServerOptions({"--sync", "normal"})->sync_every_commit);
  EXPECT_THAT(std::string(ParseServerOptions({"--sync", "sometimes"}).status().message()),
              HasSubstr("it must be full or normal"));
  EXPECT_THAT(ServerUsage(), HasSubstr("--sync full|normal"));
}

TEST(ServerOptions, TheDeployedConfigurationExampleParses) {
  const std::string example = std::string(SEMAP_PROTO_DIR) + "/../deploy/semap-server.conf.example";
  absl::StatusOr<ServerOptions> options = ParseServerOptions({"--config", example});
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->data_dir, "/var/lib/semap/data");
  EXPECT_EQ(options->import_db, "") << "the import is left for the operator to turn on";
}

TEST(ServerOptions, ErrorsNameTheFlagOrTheConfigLine) {
  EXPECT_THAT(std::string(ParseServerOptions({"--bogus", "1"}).status().message()),
              HasSubstr("unknown option --bogus"));
  EXPECT_THAT(std::string(ParseServerOptions({"--flush-every", "zero"}).status().message()),
              HasSubstr("flush-every is 'zero'"));
  EXPECT_THAT(std::string(ParseServerOptions({"--listen", "nowhere"}).status().message()),
              HasSubstr("host:port"));
  EXPECT_THAT(std::string(ParseServerOptions({"--db"}).status().message()), HasSubstr("--db needs a value"));
  testing::TempDir dir;
  testing::WriteFileBytes(dir.File("bad.conf"), "db = a.db\nthis line has no equals sign\n");
  const absl::Status status = ParseServerOptions({"--config", dir.File("bad.conf")}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("bad.conf:2: expected 'key = value'"));
  EXPECT_EQ(ParseServerOptions({"--config", dir.File("missing.conf")}).status().code(),
            absl::StatusCode::kNotFound);
  testing::WriteFileBytes(dir.File("unknown.conf"), "# fine\nbogus = 1\n");
  EXPECT_THAT(std::string(ParseServerOptions({"--config", dir.File("unknown.conf")}).status().message()),
              HasSubstr("unknown.conf:2: unknown option 'bogus'"));
}

TEST(ServerOptions, TheHelpListsEveryFlagWithTheDefaultTheCodeHas) {
  const std::string help = ServerUsage();
  const ServerOptions defaults;
  for (const std::string& shown : std::vector<std::string>{"--data-dir DIR", "--db FILE", "[" + defaults.data_dir + "]", "[" + defaults.listen + "]",
                                   "[" + std::to_string(defaults.flush_every_frames) + "]",
                                   "[" + std::to_string(defaults.max_streams) + "]", "--tokens FILE",
                                   "--allow-insecure-remote on|off", "--reflection on|off"}) {
    EXPECT_THAT(help, HasSubstr(shown));
  }
}

TEST(ServerOptions, ReflectionIsOnUnlessTurnedOffAndLoopbackIsParsed) {
  EXPECT_TRUE(ParseServerOptions({})->reflection);
  EXPECT_FALSE(ParseServerOptions({"--reflection", "off"})->reflection);
  EXPECT_THAT(std::string(ParseServerOptions({"--reflection", "maybe"}).status().message()),
              HasSubstr("reflection is 'maybe'; it must be on or off"));
  EXPECT_TRUE(IsLoopback("127.0.0.1:50051"));
  EXPECT_TRUE(IsLoopback("[::1]:0"));
  EXPECT_FALSE(IsLoopback("127.example.com:50051"));  // a name, not an address in 127/8
  EXPECT_FALSE(IsLoopback("0.0.0.0:50051"));
}

TEST(ServerOptions, WhatLooksArePlannedForIsSetWithinBoundsAndDocumented) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_DOUBLE_EQ(defaults->looks.free_space.clearance_m, 0.45);
  EXPECT_DOUBLE_EQ(defaults->looks.look_radius_m, 1.2);
  EXPECT_DOUBLE_EQ(defaults->looks.reach_m, 15.0);
  EXPECT_THAT(ServerUsage(), HasSubstr("--look-clearance M"));
  EXPECT_THAT(ServerUsage(), HasSubstr("[0.45]"));
  absl::StatusOr<ServerOptions> set =
      ParseServerOptions({"--look-clearance", "0.6", "--look-radius", "2", "--look-reach", "40"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_DOUBLE_EQ(set->looks.free_space.clearance_m, 0.6);
  EXPECT_DOUBLE_EQ(set->looks.look_radius_m, 2.0);
  EXPECT_DOUBLE_EQ(set->looks.reach_m, 40.0);
  EXPECT_THAT(std::string(ParseServerOptions({"--look-reach", "500"}).status().message()),
              HasSubstr("a distance in metres from 2 to 50"));
  EXPECT_FALSE(ParseServerOptions({"--look-clearance", "0"}).ok());
  EXPECT_FALSE(ParseServerOptions({"--look-radius", "nan"}).ok());
}

TEST(ServerOptions, TheLoadLimitsAreSetBoundedAndDocumented) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->max_watchers, 64);
  EXPECT_DOUBLE_EQ(defaults->stream_idle_s, 30.0);
  EXPECT_DOUBLE_EQ(defaults->yield_silent_s, 5.0);
  EXPECT_EQ(defaults->workers, 0);
  EXPECT_EQ(defaults->memory_budget_mb, 0);
  EXPECT_DOUBLE_EQ(defaults->session_max_age_days, 90.0);
  EXPECT_EQ(defaults->max_sessions_per_site, 10000);
  for (const char* flag : {"--max-watchers N", "--stream-idle-s S", "--yield-silent-s S", "--workers N",
                           "--site-queue N", "--memory-budget-mb MB", "--session-max-age-days D",
                           "--max-sessions-per-site N"}) {
    EXPECT_THAT(ServerUsage(), HasSubstr(flag));
  }
  absl::StatusOr<ServerOptions> set = ParseServerOptions(
      {"--max-watchers", "8", "--stream-idle-s", "2.5", "--yield-silent-s", "1", "--workers", "4", "--site-queue", "3",
       "--memory-budget-mb", "512", "--session-max-age-days", "7", "--max-sessions-per-site", "100"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_EQ(set->max_watchers, 8);
  EXPECT_DOUBLE_EQ(set->stream_idle_s, 2.5);
  EXPECT_DOUBLE_EQ(set->yield_silent_s, 1.0);
  EXPECT_EQ(set->workers, 4);
  EXPECT_EQ(set->site_queue, 3);
  EXPECT_EQ(set->memory_budget_mb, 512);
  EXPECT_DOUBLE_EQ(set->session_max_age_days, 7.0);
  EXPECT_EQ(set->max_sessions_per_site, 100);
  EXPECT_THAT(std::string(ParseServerOptions({"--stream-idle-s", "0"}).status().message()),
              HasSubstr("stream-idle-s is '0'; it must be a number of seconds from 0.1"));
  EXPECT_FALSE(ParseServerOptions({"--site-queue", "0"}).ok());
  EXPECT_FALSE(ParseServerOptions({"--workers", "-1"}).ok());
  EXPECT_FALSE(ParseServerOptions({"--session-max-age-days", "0"}).ok()) << "a robot pausing would lose its session";
}

TEST(ServerOptions, RefiningIsSetBoundedAndDocumented) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_DOUBLE_EQ(defaults->refine_idle_s, 600.0);
  EXPECT_DOUBLE_EQ(defaults->refine.apart_m, 1.5);
  EXPECT_DOUBLE_EQ(defaults->refine.join_likeness, RefineOptions{}.join_likeness);
  EXPECT_THAT(ServerUsage(), HasSubstr("--refine-idle S"));
  absl::StatusOr<ServerOptions> set = ParseServerOptions(
      {"--refine-idle", "0", "--refine-apart", "3", "--refine-join-likeness", "0.4", "--refine-join-ratio", "5"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_DOUBLE_EQ(set->refine_idle_s, 0.0);
  EXPECT_DOUBLE_EQ(set->refine.apart_m, 3.0);
  EXPECT_DOUBLE_EQ(set->refine.join_likeness, 0.4);
  EXPECT_DOUBLE_EQ(set->refine.join_ratio, 5.0);
  EXPECT_THAT(std::string(ParseServerOptions({"--refine-idle", "-1"}).status().message()),
              HasSubstr("refine-idle is '-1'"));
  EXPECT_FALSE(ParseServerOptions({"--refine-apart", "0.1"}).ok()) << "closer than a track's footprint wanders";
  EXPECT_FALSE(ParseServerOptions({"--refine-join-ratio", "0.5"}).ok());
  EXPECT_FALSE(ParseServerOptions({"--refine-join-likeness", "nan"}).ok());
}

TEST(ServerOptions, TheObjectRuleAndTheMapSessionMatchingAreSetAndTheirDefaultsDocumented) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_FALSE(defaults->match_defining_scans);
  EXPECT_DOUBLE_EQ(defaults->objects.near_distance_m, 0.75);
  EXPECT_DOUBLE_EQ(defaults->objects.join.join_likeness, 0.5);
  EXPECT_DOUBLE_EQ(defaults->objects.join.join_likeness_near, 0.05);
  EXPECT_DOUBLE_EQ(defaults->objects.join.join_likeness_missing, 0.5);
  EXPECT_DOUBLE_EQ(defaults->objects.join_min_similarity, 0.5);
  EXPECT_EQ(defaults->objects.absence.scans_to_miss, 10);
  EXPECT_THAT(ServerUsage(), HasSubstr("[0.75]"));
  EXPECT_THAT(ServerUsage(), HasSubstr("[0.05]"));
  EXPECT_THAT(ServerUsage(), HasSubstr("[off]"));
  absl::StatusOr<ServerOptions> set = ParseServerOptions({"--match-map-session", "on", "--object-near-distance", "1.5"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_TRUE(set->match_defining_scans);
  EXPECT_DOUBLE_EQ(set->objects.near_distance_m, 1.5);
  EXPECT_THAT(std::string(ParseServerOptions({"--match-map-session", "yes"}).status().message()),
              HasSubstr("must be on or off"));
  EXPECT_THAT(std::string(ParseServerOptions({"--object-near-distance", "-1"}).status().message()),
              HasSubstr("a distance in metres from 0 to 5"));
  absl::StatusOr<ServerOptions> gone =
      ParseServerOptions({"--object-gone-scans", "0", "--object-join-likeness-gone", "0.1"});
  ASSERT_TRUE(gone.ok()) << gone.status();
  EXPECT_EQ(gone->objects.absence.scans_to_miss, 0);
  EXPECT_DOUBLE_EQ(gone->objects.join.join_likeness_missing, 0.1);
  EXPECT_FALSE(ParseServerOptions({"--object-gone-scans", "-3"}).ok());
  EXPECT_DOUBLE_EQ(defaults->objects.join.gone_ahead_likeness, 0.3);
  EXPECT_DOUBLE_EQ(defaults->objects.join.gone_ahead_ratio, 3.0);
  absl::StatusOr<ServerOptions> ahead =
      ParseServerOptions({"--object-gone-ahead-likeness", "1", "--object-gone-ahead-ratio", "3.5"});
  ASSERT_TRUE(ahead.ok()) << ahead.status();
  EXPECT_DOUBLE_EQ(ahead->objects.join.gone_ahead_likeness, 1.0);
  EXPECT_DOUBLE_EQ(ahead->objects.join.gone_ahead_ratio, 3.5);
  EXPECT_THAT(std::string(ParseServerOptions({"--object-gone-ahead-ratio", "0.5"}).status().message()),
              HasSubstr("a number from 1 to 100"));
}

TEST(ServerOptions, CameraFramesAreDroppedWhenTheWorkersAreBusyUnlessToldToWait) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_FALSE(defaults->rgbd_wait_when_busy);
  EXPECT_THAT(ServerUsage(), HasSubstr("--rgbd-when-busy drop|wait"));
  absl::StatusOr<ServerOptions> wait = ParseServerOptions({"--rgbd-when-busy", "wait"});
  ASSERT_TRUE(wait.ok()) << wait.status();
  EXPECT_TRUE(wait->rgbd_wait_when_busy);
  EXPECT_THAT(std::string(ParseServerOptions({"--rgbd-when-busy", "block"}).status().message()),
              HasSubstr("rgbd-when-busy is 'block'; it must be drop or wait"));
}

TEST(ServerOptions, TheMapLimitsAreSetBoundedAndTheirDefaultsDocumented) {
  absl::StatusOr<ServerOptions> defaults = ParseServerOptions({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_DOUBLE_EQ(defaults->max_map_side_m, 500.0);
  EXPECT_DOUBLE_EQ(defaults->mapping_range_m, 100.0);
  EXPECT_EQ(defaults->max_map_cells, 16777216u);
  EXPECT_THAT(ServerUsage(), HasSubstr("(OUT_OF_RANGE)  [500]"));
  EXPECT_THAT(ServerUsage(), HasSubstr("[16777216]"));
  absl::StatusOr<ServerOptions> set =
      ParseServerOptions({"--max-map-side", "120", "--mapping-range", "30", "--max-map-cells", "1000"});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_DOUBLE_EQ(set->max_map_side_m, 120.0);
  EXPECT_DOUBLE_EQ(set->mapping_range_m, 30.0);
  EXPECT_EQ(set->max_map_cells, 1000u);
  EXPECT_THAT(std::string(ParseServerOptions({"--max-map-side", "5000"}).status().message()),
              HasSubstr("from 10 to 2000"));
  EXPECT_THAT(std::string(ParseServerOptions({"--mapping-range", "0"}).status().message()), HasSubstr("from 1 to 1000"));
  EXPECT_FALSE(ParseServerOptions({"--max-map-cells", "0"}).ok());
}

TEST(ServerOptions, HelpIsRecognised) {
  absl::StatusOr<ServerOptions> options = ParseServerOptions({"--db", "x", "--help"});
  ASSERT_TRUE(options.ok());
  EXPECT_TRUE(options->help);
}

}  // namespace
}  // namespace semap::server

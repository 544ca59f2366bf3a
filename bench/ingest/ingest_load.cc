#include "bench/ingest/ingest_load.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"

namespace semap::bench {
namespace {

using Clock = std::chrono::steady_clock;

std::string SiteName(int k) { return absl::StrCat("bench-", k); }

double Percentile(std::vector<double> values, double share) {
  if (values.empty()) return 0.0;
  const auto at = static_cast<std::size_t>(share * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at), values.end());
  return values[at];
}

// Acknowledgements as they come: when (seconds since the start) and how late (ms).
class Acknowledgements {
 public:
  void Add(double at_s, double latency_ms) {
    std::lock_guard<std::mutex> lock(mutex_);
    acks_.push_back({at_s, latency_ms});
  }
  // The latencies of acknowledgements at or after `from_s` and before `to_s`.
  std::vector<double> Between(double from_s, double to_s) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> latencies;
    for (const auto& [at, latency] : acks_) {
      if (at >= from_s && at < to_s) latencies.push_back(latency);
    }
    return latencies;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<double, double>> acks_;
};

// One robot: the touring day from its own starting point, round and round (each lap's
// clock after the last one's), paced at the rate, until the time is up.
struct Robot {
  int index = 0;
  std::string site;
  std::size_t first_frame = 0;
  double phase_s = 0.0;  // when within each period its frames are due
};

client::StreamSummary StreamRobot(const std::string& address, const RecordedFleet& fleet, const Robot& robot,
                                  const LoadOptions& options, Clock::time_point start, Acknowledgements& acks) {
  const std::vector<v1::SensorFrame>& tour = fleet.touring_day;
  const double lap_s = tour.back().timestamp() - tour.front().timestamp() + 1.0 / std::max(options.rate_hz, 1.0);
  const double t0 = tour[robot.first_frame].timestamp();
  std::vector<Clock::time_point> sent(1, start);  // by sequence; sequence 0 is unused
  std::mutex sent_mutex;
  uint64_t sequence = 0;
  auto next = [&]() -> std::optional<v1::SensorFrame> {
    const double due_s = options.rate_hz > 0 ? robot.phase_s + static_cast<double>(sequence) / options.rate_hz : 0.0;
    const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due_s));
    if (options.rate_hz > 0) std::this_thread::sleep_until(due);
    if (Clock::now() - start >= std::chrono::duration<double>(options.seconds)) return std::nullopt;
    const std::size_t at = robot.first_frame + sequence;
    v1::SensorFrame frame = tour[at % tour.size()];
    frame.set_site_id(robot.site);
    frame.set_session_id(absl::StrCat("robot-", robot.index));
    frame.set_robot_id(absl::StrCat("robot-", robot.index));
    frame.set_sequence(++sequence);
    frame.set_timestamp(frame.timestamp() - t0 + lap_s * static_cast<double>(at / tour.size()));
    // Paced, a frame's latency counts from when it was due, so that a robot held up by
    // flow control sees its delay; as fast as possible, from when it was handed over.
    std::lock_guard<std::mutex> lock(sent_mutex);
    sent.push_back(options.rate_hz > 0 ? due : Clock::now());
    return frame;
  };
  auto on_event = [&](const v1::PerceptionEvent& event) {
    if (!event.has_frame_accepted()) return;
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(sent_mutex);
    const uint64_t s = event.frame_accepted().sequence();
    if (s >= sent.size()) return;
    acks.Add(std::chrono::duration<double>(now - start).count(),
             std::chrono::duration<double, std::milli>(now - sent[s]).count());
  };
  client::SemapClient client(address);
  return client::StreamFrames(*client.channel(), next, on_event);
}

}  // namespace

absl::Status MapSites(const std::string& address, const RecordedFleet& fleet, int sites) {
  std::vector<std::thread> mappers;
  std::vector<absl::Status> outcomes(static_cast<std::size_t>(sites));
  for (int k = 0; k < sites; ++k) {
    mappers.emplace_back([&, k] {
      client::SemapClient client(address);
      absl::StatusOr<v1::MapInfo> made = client.CreateMap(SiteName(k), "semap-bench-ingest", 0.0);
      if (!made.ok() && made.status().code() != absl::StatusCode::kAlreadyExists) {
        outcomes[k] = made.status();
        return;
      }
      if (made.ok()) {  // a new site: mapped by the first day
        std::size_t i = 0;
        auto next = [&]() -> std::optional<v1::SensorFrame> {
          if (i >= fleet.mapping_day.size()) return std::nullopt;
          v1::SensorFrame frame = fleet.mapping_day[i++];
          frame.set_site_id(SiteName(k));
          frame.set_session_id("mapping-day");
          return frame;
        };
        outcomes[k] = client::StreamFrames(*client.channel(), next).status;
      }
    });
  }
  for (std::thread& t : mappers) t.join();
  for (const absl::Status& s : outcomes) {
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

// Every robot's acknowledged durable_sequence against what its site now holds.
void CheckDurable(const std::string& address, const std::vector<client::StreamSummary>& summaries,
                  const LoadOptions& options, LoadReport& report) {
  client::SemapClient client(address);
  for (int i = 0; i < options.robots; ++i) {
    const uint64_t acknowledged = summaries[static_cast<std::size_t>(i)].durable_sequence;
    if (acknowledged == 0) continue;
    absl::StatusOr<v1::MapInfo> map = client.GetMap(SiteName(i % options.sites), absl::StrCat("robot-", i));
    if (!map.ok()) {
      report.check_error = std::string(map.status().message());
      return;
    }
    ++report.robots_checked;
    const uint64_t stored = map->sessions_size() == 0 ? 0 : map->sessions(0).durable_sequence();
    if (stored < acknowledged) ++report.robots_behind_acknowledged;
  }
}

LoadReport RunLoad(const std::string& address, const RecordedFleet& fleet, const LoadOptions& options,
                   const std::function<void(const LoadProgress&)>& progress) {
  Acknowledgements acks;
  std::vector<client::StreamSummary> summaries(static_cast<std::size_t>(options.robots));
  const int per_site = (options.robots + options.sites - 1) / options.sites;
  const std::size_t stride = fleet.touring_day.size() / static_cast<std::size_t>(std::max(per_site, 1));
  std::mt19937_64 phases(options.phase_seed);
  std::uniform_real_distribution<double> within_period(0.0, options.rate_hz > 0 ? 1.0 / options.rate_hz : 0.0);
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> robots;
  for (int i = 0; i < options.robots; ++i) {
    const double phase_s = options.aligned_phases ? 0.0 : within_period(phases);
    const Robot robot{i, SiteName(i % options.sites), static_cast<std::size_t>(i / options.sites) * stride, phase_s};
    robots.emplace_back([&, robot] { summaries[robot.index] = StreamRobot(address, fleet, robot, options, start, acks); });
  }
  std::atomic<bool> done{false};
  std::thread reporter([&] {
    for (int second = 1; !done; ++second) {
      std::this_thread::sleep_until(start + std::chrono::seconds(second));
      const std::vector<double> last = acks.Between(second - 1, second);
      progress({static_cast<double>(second), static_cast<double>(last.size()), Percentile(last, 0.99)});
    }
  });
  for (std::thread& t : robots) t.join();
  LoadReport report;
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  done = true;
  reporter.join();
  for (const client::StreamSummary& s : summaries) {
    report.frames_sent += s.frames_sent;
    report.frames_accepted += s.frames_accepted;
    report.frames_rejected += s.frames_rejected;
    ++report.stream_endings[absl::StatusCodeToString(s.status.code())];
  }
  // The window ends when the robots stop sending: after that only their streams' ends
  // are acknowledged.
  const double until = std::min(options.seconds, report.seconds);
  const std::vector<double> sustained = acks.Between(options.warmup_s, until);
  const double window = std::max(until - options.warmup_s, 1e-9);
  report.frames_after_warmup = sustained.size();
  report.sustained_frames_per_s = static_cast<double>(sustained.size()) / window;
  report.p50_ms = Percentile(sustained, 0.5);
  report.p99_ms = Percentile(sustained, 0.99);
  report.max_ms = sustained.empty() ? 0.0 : *std::max_element(sustained.begin(), sustained.end());
  const std::vector<double> late = acks.Between(until / 2, until);
  report.late_p50_ms = Percentile(late, 0.5);
  report.late_p99_ms = Percentile(late, 0.99);
  CheckDurable(address, summaries, options, report);
  return report;
}

}  // namespace semap::bench

// semap-eval: reproduces the thesis's experiments on the simulator, writes CSV tables and
// PNG figures into an output folder, and prints one JSON line of headline numbers last.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "flags/flag_set.h"
#include "eval/clustering_experiments.h"
#include "eval/described_runs.h"
#include "eval/live_experiment.h"
#include "eval/modality_experiment.h"
#include "eval/localisation_experiment.h"
#include "robot-agent/sim/scenario.h"
#include "eval/server_child.h"
#include "eval/recognition_dataset.h"
#include "eval/recognition_experiments.h"

namespace {

constexpr char kHead[] = R"(usage: semap-eval recognition [options]
       semap-eval clustering-sim [options]
       semap-eval clustering [options]
       semap-eval live [options]
       semap-eval localisation [options]

Reproduces the laser recognition experiments of the thesis (chapters 4 and 5) on the
simulator's lab: spiral runs for (a) dictionary thresholds, Table 4.1, and (b) recognition
against trajectory length, Figure 4.7; approach-and-circle runs for (c) bag- against
graph-of-views, Tables 5.3 and 5.4, (d) every similarity function, Table 5.6, and
(e) merging labelled models, Table 5.7. Writes <name>.csv and <name>_<k>.png per
experiment into the output folder; progress goes to stderr, and the last line on stdout
is one JSON object of headline numbers.

clustering-sim reproduces the simulated learning of thesis 6.4.2 (Figures 6.12, 6.15):
objects as random view sequences sharing up to a resemblance, partial noisy stretches of
them as graphs-of-views, learned one by one by graph clustering as the thesis writes it,
by our consolidating variant and by sequential clustering; then the same in several
worlds, and sweeps of the number of objects, the partial length and the noise, with the
time per learning step and the memory kept. clustering compares sequential and
graph clustering on the approach-and-circle runs' models (thesis 6.4.3, Figures 6.16 to
6.18), with label-by-cluster matrices.

live streams the days scenario (thesis 3.5.2: runs of the house with objects moved
between them; --scenario thesis-live: the thesis's one room with 8 objects) through a
real semap-server over gRPC, one site per seed, and scores the object memory it builds
against the simulator's truth: learned objects against distinct objects seen, corrupted
objects, duplicates, how often a re-observation (a track of 20 or more views) joins its
object, the WhereIs error of every object seen after its last move (and for moved
things, whether its first place or one of its first 3 candidates is right), the walking
person's objects and how many ListObjects lists, and how often each part of the object
rule (Recognition.rule) chose right. It
starts its own server (beside this program, on a fresh database in the output
folder) unless --server names one.

localisation (perception in any building) maps each simulated world with a first session
of exact odometry, then streams a second one from an unknown start, with each laser and
each odometry error model, one site per case, and scores how the second is placed: the
share of frames within 10 cm and 2 degrees after its first 50, when it was first
localised, the worst error and frames localised more than 0.5 m off. Real logs are split
into their even scans (the map, at corrected poses) and odd ones (odometry 3 % too long
with 2 degrees of heading per metre). The same worlds with nothing movable in them count
tracks of 20 or more views: there should be none.
)";

// Every flag with its default (what an unset flag reads as); --help is made from these.
const std::vector<semap::flags::Flag>& EvalFlags() {
  static const std::vector<semap::flags::Flag> kFlags = {
      {"out", "DIR", "output folder, created if missing", "eval-out"},
      {"trials", "N", "random dictionaries and splits per experiment", "10"},
      {"seed", "N", "seed of the simulator and the trials", "1"},
      {"laser-rate", "HZ", "simulated laser rate", "10"},
      {"spiral-runs", "N", "spirals per object", "4"},
      {"approach-runs", "N", "approach-and-circle runs per object", "6"},
      {"objects", "A,B,...", "catalogue types to record (empty: every movable type but the person)", ""},
      {"experiments", "LIST", "recognition: letters of the experiments to run (f: Table 5.5, the\n"
                              "descriptor types, with the camera)", "abcde"},
      {"modalities", "laser|all", "recognition: all records the approach runs with the camera too (2 Hz,\n"
                                  "320 x 240), describes them with the five types and adds (f)", "laser"},
      {"modality-similarity", "NAME", "recognition (f): the similarity function a test model is compared\n"
                                      "with the gallery by (core/recognition/similarity.h)", "intersection_size"},
      {"sim-objects", "N", "clustering-sim: objects", "10"},
      {"models", "N", "clustering-sim: partial models learned", "2000"},
      {"resemblance", "F", "clustering-sim: shared share of the sequences, 0-1", "0.5"},
      {"max-partial", "F", "clustering-sim: longest partial model, share of a sequence", "0.3"},
      {"noise", "F", "clustering-sim: share of a partial model's views replaced", "0.05"},
      {"sweep-objects", "LIST", "clustering-sim: objects of the sweep (none: skip sweeps)", "10,50,200,1000"},
      {"worlds", "N", "clustering-sim: worlds (seeds from --seed on) learned for the table of\n"
                      "final counts per world", "5"},
      {"similarity", "NAME", "clustering, clustering-sim: the edge weight of the thesis's graph\nclustering",
       "intersection_over_union"},
      {"consolidate-similarity", "NAME", "clustering, clustering-sim: the edge weight of consolidating graph\n"
                                         "clustering", "overlap_coefficient"},
      {"consolidate-min", "F", "clustering, clustering-sim: the edge weight at which consolidating\n"
                               "graph clustering unites two models", "0.5"},
      {"high-inclusion", "F", "clustering, clustering-sim: the inclusion at which a model counts as\n"
                              "wholly included in another (the thesis's)", "0.95"},
      {"seeds", "N", "live, localisation: seeds from --seed on, one site each", "5"},
      {"runs", "N", "live: days per seed (the thesis's)", "8"},
      {"scenario", "days|thesis-live", "live: the house's days, or the thesis's own live experiment (one room,\n"
                                       "8 objects, 4 moved between runs, nobody walking)", "days"},
      {"rgbd", "on|off", "live: the robot also sends RGB-D frames (2 a second, 320 x 240), which the\n"
                         "server segments, describes and adds to its models", "off"},
      {"own-poses", "on|off", "live: the robot sends the poses of its own localiser (the true pose with\n"
                              "2 cm and 0.6 degrees of error), checked by the server instead of\n"
                              "localising it", "off"},
      {"camera-only-from", "DAY", "live: from this day on (0: the first) the robot has no laser, only its\n"
                                  "camera; needs --own-poses on and --rgbd on (-1: never)", "-1"},
      {"camera-height", "M", "live: the camera's height above the floor (the simulator's: 0.9)", ""},
      {"camera-tilt", "DEG", "live: how far the camera looks down (the simulator's: 20)", ""},
      {"small-things", "N", "live: N small things (mugs, a bottle, a book, a tea box) on the house's\n"
                            "tops, two moved a day, scored apart in live_small.csv (seen by the\n"
                            "camera only: with --rgbd on)", "0"},
      {"look-again", "BUDGET", "live: after each day's tour the robot drives the routes SuggestLooks\n"
                               "gives, up to BUDGET times the tour's length (0.5: half as many\n"
                               "metres again; 0: it does not look again)", "0"},
      {"answers-per-day", "N", "live: after each day a simulated user answers at most N of the questions\n"
                                 "the service asks (Objects.ListQuestions) from the simulator's truth", "0"},
      {"refine", "on|off", "live: after each day (and its looks) the site is refined with hindsight\n"
                           "(Objects.Refine)", "off"},
      {"server", "HOST:PORT", "live: a running semap-server to use instead of starting one (TLS and a\n"
                              "token from $SEMAP_TLS_CA and $SEMAP_TOKEN, docs/security.md)", ""},
      {"server-binary", "PATH", "live: the semap-server to start (empty: the one beside semap-eval)", ""},
      {"loc-worlds", "LIST", "localisation: simulated worlds", "house,hall,corridor,office"},
      {"lasers", "LIST", "localisation: hokuyo, sick", "hokuyo,sick"},
      {"odometry", "LIST", "localisation: exact, scale1, scale3, bias, default", "exact,scale1,scale3,bias"},
      {"logs", "LIST", "localisation: dense logs in the data folder (none: skip)",
       "csail.log,freiburg-079-corrected.log.gz,intel-corrected.log.gz"},
      {"sparse-logs", "LIST", "localisation: sparse logs", "aces-corrected.log.gz,fhw-corrected.log.gz"},
      {"frames", "on|off", "localisation: also write localisation_frames.csv, every frame of every\n"
                           "second session with its truth and where it was placed", "off"},
      {"data", "DIR", "localisation: the real logs (empty: $SEMAP_DATA_DIR, else the data folder\n"
                      "found when semap-eval was built)", ""},
      {"help", "", "show this text", ""},
  };
  return kFlags;
}

const semap::flags::FlagSet& EvalFlagSet() {
  static const semap::flags::FlagSet* const kSet = [] {
    auto* set = new semap::flags::FlagSet(kHead);
    set->Section("options");
    for (const semap::flags::Flag& f : EvalFlags()) set->Add(f);
    return set;
  }();
  return *kSet;
}

int Usage(const std::string& problem) {
  std::cerr << "semap-eval: " << problem << "\n\nsee semap-eval --help\n";
  return 2;
}

bool ParseFraction(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size() && out >= 0.0 && out <= 1.0;
  } catch (...) {
    return false;
  }
}

bool ParseCount(const std::string& text, long low, long high, long& out) {
  try {
    std::size_t used = 0;
    out = std::stol(text, &used);
    return used == text.size() && out >= low && out <= high;
  } catch (...) {
    return false;
  }
}

// The learners' options from the flags; the problem with them, or "".
std::string LearnerOptions(const std::map<std::string, std::string>& values, semap::eval::ClusteringLearners& learners) {
  learners.literal.similarity = values.at("similarity");
  if (!semap::MakeGraphSimilarity(learners.literal.similarity)) return "unknown --similarity " + learners.literal.similarity;
  learners.consolidating.similarity = values.at("consolidate-similarity");
  if (!semap::MakeGraphSimilarity(learners.consolidating.similarity)) {
    return "unknown --consolidate-similarity " + learners.consolidating.similarity;
  }
  if (!ParseFraction(values.at("consolidate-min"), learners.consolidating.consolidate_min_similarity)) {
    return "--consolidate-min must be 0 to 1";
  }
  double inclusion = 0.0;
  if (!ParseFraction(values.at("high-inclusion"), inclusion)) return "--high-inclusion must be 0 to 1";
  learners.literal.high_inclusion_threshold = learners.consolidating.high_inclusion_threshold = inclusion;
  return "";
}

std::string Json(const std::map<std::string, double>& values) {
  std::string out = "{";
  for (const auto& [key, value] : values) {
    if (out.size() > 1) out += ",";
    absl::StrAppend(&out, "\"", key, "\":", value);
  }
  return out + "}";
}

void Progress(const std::string& what, int done, int total) {
  std::cerr << "\r" << what << " " << done << "/" << total << std::flush;
  if (done == total) std::cerr << "\n";
}

// live: --own-poses, --small-things, --camera-height, --camera-tilt and --camera-only-from
// (after --rgbd).
absl::Status ParseRobotSensors(const std::map<std::string, std::string>& values, semap::eval::LiveOptions& live) {
  const std::string& own = values.at("own-poses");
  if (own != "on" && own != "off") return absl::InvalidArgumentError("--own-poses must be on or off");
  live.own_poses = own == "on";
  long small = 0;
  if (!ParseCount(values.at("small-things"), 0, 50, small)) return absl::InvalidArgumentError("--small-things must be 0 to 50");
  live.small_things = static_cast<int>(small);
  double mount = 0;
  if (!values.at("camera-height").empty()) {
    if (!absl::SimpleAtod(values.at("camera-height"), &mount) || !(mount >= 0.05 && mount <= 5)) {
      return absl::InvalidArgumentError("--camera-height must be 0.05 to 5 metres");
    }
    live.camera_height_m = mount;
  }
  if (!values.at("camera-tilt").empty()) {
    if (!absl::SimpleAtod(values.at("camera-tilt"), &mount) || !(mount >= -30 && mount <= 89)) {
      return absl::InvalidArgumentError("--camera-tilt must be -30 to 89 degrees");
    }
    live.camera_tilt_deg = mount;
  }
  long from = 0;
  if (values.at("camera-only-from") == "-1") return absl::OkStatus();
  if (!ParseCount(values.at("camera-only-from"), 0, 100, from)) {
    return absl::InvalidArgumentError("--camera-only-from must be a day, 0 to 100, or -1 for never");
  }
  if (!live.own_poses || live.rgbd_rate_hz <= 0) {
    return absl::InvalidArgumentError("--camera-only-from needs --own-poses on and --rgbd on");
  }
  live.camera_only_from_run = static_cast<int>(from);
  return absl::OkStatus();
}

absl::StatusOr<std::vector<semap::eval::ExperimentOutput>> RunLive(const std::map<std::string, std::string>& values, long seed,
                                                     long rate) {
  long seeds = 0, runs = 0;
  if (!ParseCount(values.at("seeds"), 1, 1000, seeds)) return absl::InvalidArgumentError("--seeds must be 1 to 1000");
  if (!ParseCount(values.at("runs"), 2, 100, runs)) return absl::InvalidArgumentError("--runs must be 2 to 100");
  semap::eval::LiveOptions live;
  live.first_seed = static_cast<uint64_t>(seed);
  live.seeds = static_cast<int>(seeds);
  live.runs = static_cast<int>(runs);
  live.laser_rate_hz = static_cast<double>(rate);
  if (values.at("rgbd") != "on" && values.at("rgbd") != "off") return absl::InvalidArgumentError("--rgbd must be on or off");
  if (values.at("rgbd") == "on") live.rgbd_rate_hz = semap::eval::LiveOptions::kCameraRateHz;
  if (absl::Status sensors = ParseRobotSensors(values, live); !sensors.ok()) return sensors;
  if (!absl::SimpleAtod(values.at("look-again"), &live.look_again) || !(live.look_again >= 0 && live.look_again <= 100)) {
    return absl::InvalidArgumentError("--look-again must be a share of the tour's length, 0 to 100");
  }
  if (values.at("refine") != "on" && values.at("refine") != "off") return absl::InvalidArgumentError("--refine must be on or off");
  live.refine = values.at("refine") == "on";
  long answers = 0;
  if (!ParseCount(values.at("answers-per-day"), 0, 20, answers)) {
    return absl::InvalidArgumentError("--answers-per-day must be 0 to 20 (the server asks at most 20 at once)");
  }
  live.answers_per_day = static_cast<int>(answers);
  live.scenario = values.at("scenario");
  if (live.scenario != "days" && live.scenario != semap::eval::kThesisLiveScenario) {
    return absl::InvalidArgumentError("--scenario must be days or thesis-live");
  }
  live.server = values.at("server");
  std::unique_ptr<semap::eval::ServerChild> child;
  if (live.server.empty()) {
    absl::StatusOr<std::unique_ptr<semap::eval::ServerChild>> started =
        semap::eval::ServerChild::Start(values.at("server-binary"), values.at("out") + "/live-server");
    if (!started.ok()) return started.status();
    child = std::move(*started);
    live.server = child->address();
    std::cerr << "live: semap-server started on " << live.server << "\n";
  }
  return semap::eval::RunLiveExperiment(live, [](const std::string& line) { std::cerr << "live: " << line << "\n"; });
}

std::vector<std::string> List(const std::string& text) {
  if (text == "none") return {};
  return absl::StrSplit(text, ',', absl::SkipEmpty());
}

absl::StatusOr<std::vector<semap::eval::ExperimentOutput>> RunLocalisation(const std::map<std::string, std::string>& values,
                                                                           long seed, long rate) {
  long seeds = 0;
  if (!ParseCount(values.at("seeds"), 1, 1000, seeds)) return absl::InvalidArgumentError("--seeds must be 1 to 1000");
  semap::eval::LocalisationOptions options;
  options.first_seed = static_cast<uint64_t>(seed);
  options.seeds = static_cast<int>(seeds);
  options.laser_rate_hz = static_cast<double>(rate);
  options.worlds = List(values.at("loc-worlds"));
  options.lasers = List(values.at("lasers"));
  options.odometry = List(values.at("odometry"));
  options.dense_logs = List(values.at("logs"));
  options.sparse_logs = List(values.at("sparse-logs"));
  if (values.at("frames") != "on" && values.at("frames") != "off") {
    return absl::InvalidArgumentError("--frames must be on or off");
  }
  options.frame_table = values.at("frames") == "on";
  for (const std::string& laser : options.lasers) {
    if (absl::StatusOr<semap::sim::LaserModel> l = semap::sim::LaserByName(laser); !l.ok()) return l.status();
  }
  for (const std::string& model : options.odometry) {
    if (absl::StatusOr<semap::sim::OdometryModel> m = semap::sim::OdometryByName(model); !m.ok()) return m.status();
  }
  options.data_dir = values.at("data");
  if (options.data_dir.empty()) {
    const char* env = std::getenv("SEMAP_DATA_DIR");
    options.data_dir = env != nullptr && *env != '\0' ? env : SEMAP_DEFAULT_DATA_DIR;
  }
  const std::size_t cases = static_cast<std::size_t>(seeds) *
      (options.worlds.size() * options.lasers.size() * (options.odometry.size() + 1) + options.dense_logs.size() +
       options.sparse_logs.size());
  std::cerr << "localisation: " << cases << " cases on " << options.threads << " threads\n";
  return semap::eval::RunLocalisationExperiment(options,
                                                [](const std::string& line) { std::cerr << "localisation: " << line << "\n"; });
}

using Outputs = std::vector<semap::eval::ExperimentOutput>;

absl::Status BadFlag(const std::string& problem) { return absl::InvalidArgumentError(problem); }

// The flags every suite reads, checked.
struct CommonArgs {
  long trials = 0, seed = 0, rate = 0, spiral_runs = 0, approach_runs = 0;
  // The experiments' letters; --modalities all adds f, which needs the camera.
  std::string experiments;
};

bool Wants(const CommonArgs& args, char experiment) { return args.experiments.find(experiment) != std::string::npos; }

// Experiment f (Table 5.5) compares the descriptor types, the camera's among them: the
// approach runs record the camera exactly when it runs.
bool WithCamera(const CommonArgs& args) { return Wants(args, 'f'); }

absl::StatusOr<CommonArgs> ParseCommon(const std::map<std::string, std::string>& values) {
  CommonArgs a;
  if (!ParseCount(values.at("trials"), 1, 1000, a.trials)) return BadFlag("--trials must be 1 to 1000");
  if (!ParseCount(values.at("seed"), 0, 1L << 40, a.seed)) return BadFlag("--seed must be a non-negative number");
  if (!ParseCount(values.at("laser-rate"), 1, 100, a.rate)) return BadFlag("--laser-rate must be 1 to 100 Hz");
  if (!ParseCount(values.at("spiral-runs"), 2, 20, a.spiral_runs)) return BadFlag("--spiral-runs must be 2 to 20");
  if (!ParseCount(values.at("approach-runs"), 2, 12, a.approach_runs)) return BadFlag("--approach-runs must be 2 to 12");
  a.experiments = values.at("experiments");
  const std::string& modalities = values.at("modalities");
  if (modalities != "laser" && modalities != "all") return BadFlag("--modalities must be laser or all");
  if (a.experiments.empty() || a.experiments.find_first_not_of("abcdef") != std::string::npos) {
    return BadFlag("--experiments takes letters of abcdef");
  }
  if (modalities == "all" && !Wants(a, 'f')) a.experiments += 'f';
  return a;
}

// Records simulated runs of the lab and describes them, with progress on stderr; their
// view counts go into the headline.
class RunRecorder {
 public:
  RunRecorder(const std::map<std::string, std::string>& values, const CommonArgs& args,
              std::map<std::string, double>& headline)
      : args_(args), headline_(headline) {
    dataset_.laser_rate_hz = static_cast<double>(args.rate);
    dataset_.seed = static_cast<uint64_t>(args.seed);
    if (!values.at("objects").empty()) dataset_.object_types = absl::StrSplit(values.at("objects"), ',');
  }

  absl::StatusOr<std::vector<semap::eval::DescribedRun>> Record(semap::sim::ScenarioKind kind, long runs,
                                                                 const std::vector<semap::DescriptorType>& types,
                                                                 const std::string& name) {
    dataset_.kind = kind;
    dataset_.runs_per_object = static_cast<int>(runs);
    absl::StatusOr<std::vector<semap::eval::RecordedRun>> recorded =
        semap::eval::RecordRuns(dataset_, [&](int d, int t) { Progress("simulating " + name + " runs", d, t); });
    if (!recorded.ok()) return recorded.status();
    std::size_t views = 0, camera_views = 0;
    for (const auto& r : *recorded) {
      views += r.views.size();
      camera_views += r.camera_views.size();
    }
    std::cerr << name << ": " << recorded->size() << " runs, " << views << " laser views, " << camera_views
              << " camera views\n";
    headline_[name + "_views"] = static_cast<double>(views);
    if (camera_views > 0) headline_[name + "_camera_views"] = static_cast<double>(camera_views);
    return semap::eval::DescribeRuns(*recorded, types, [&](int d, int t) { Progress("describing " + name + " views", d, t); });
  }

  // The approach-and-circle runs described with the laser's TLD and size, as chapter 5 and
  // 6.4.3 use them, and with the camera's three descriptors when it records.
  absl::StatusOr<std::vector<semap::eval::DescribedRun>> Approach() {
    std::vector<semap::DescriptorType> types = {semap::DescriptorType::kTld, semap::DescriptorType::kSize};
    dataset_.rgbd_rate_hz = 0.0;
    if (WithCamera(args_)) {
      dataset_.rgbd_rate_hz = semap::eval::DatasetOptions::kCameraRateHz;
      types.insert(types.end(), {semap::DescriptorType::kSurflet, semap::DescriptorType::kTbgr,
                                 semap::DescriptorType::kColour});
    }
    return Record(semap::sim::ScenarioKind::kApproach, args_.approach_runs, types, "approach");
  }

 private:
  const CommonArgs& args_;
  std::map<std::string, double>& headline_;
  semap::eval::DatasetOptions dataset_;
};

absl::StatusOr<Outputs> RunClusteringSim(const std::map<std::string, std::string>& values, long seed) {
  long sim_objects = 0, models = 0, worlds = 0;
  semap::eval::ClusteringSimulationOptions simulation;
  if (!ParseCount(values.at("sim-objects"), 1, 100000, sim_objects)) return BadFlag("--sim-objects must be 1 to 100000");
  if (!ParseCount(values.at("models"), 1, 10000000, models)) return BadFlag("--models must be 1 to 10^7");
  if (!ParseFraction(values.at("resemblance"), simulation.resemblance)) return BadFlag("--resemblance must be 0 to 1");
  if (!ParseFraction(values.at("max-partial"), simulation.max_partial)) return BadFlag("--max-partial must be 0 to 1");
  if (!ParseFraction(values.at("noise"), simulation.noise)) return BadFlag("--noise must be 0 to 1");
  if (!ParseCount(values.at("worlds"), 1, 1000, worlds)) return BadFlag("--worlds must be 1 to 1000");
  std::vector<int> sweep;
  if (values.at("sweep-objects") != "none") {
    for (absl::string_view part : absl::StrSplit(values.at("sweep-objects"), ',')) {
      long n = 0;
      if (!ParseCount(std::string(part), 1, 100000, n)) return BadFlag("--sweep-objects takes counts like 10,50 or none");
      sweep.push_back(static_cast<int>(n));
    }
  }
  simulation.objects = static_cast<int>(sim_objects);
  simulation.models = static_cast<int>(models);
  simulation.seed = static_cast<uint64_t>(seed);
  semap::eval::ClusteringLearners learners;
  if (std::string problem = LearnerOptions(values, learners); !problem.empty()) return BadFlag(problem);
  Outputs outputs;
  std::cerr << "learning " << simulation.models << " simulated models of " << simulation.objects << " objects...\n";
  outputs.push_back(semap::eval::ClusteringEvolution(simulation, learners));
  std::cerr << "the same in " << worlds << " worlds...\n";
  outputs.push_back(semap::eval::ClusteringWorlds(simulation, learners, static_cast<int>(worlds)));
  if (!sweep.empty()) {
    std::cerr << "sweeps: objects, partial length, noise...\n";
    outputs.push_back(semap::eval::ClusteringSweeps(simulation, learners, sweep));
  }
  return outputs;
}

absl::StatusOr<Outputs> RunClustering(const std::map<std::string, std::string>& values, const CommonArgs& args,
                                      RunRecorder& recorder) {
  semap::eval::ClusteringLearners learners;
  if (std::string problem = LearnerOptions(values, learners); !problem.empty()) return BadFlag(problem);
  absl::StatusOr<std::vector<semap::eval::DescribedRun>> approach = recorder.Approach();
  if (!approach.ok()) return approach.status();
  std::cerr << "sequential against graph clustering...\n";
  return Outputs{semap::eval::ClusteringOnApproachRuns(*approach, learners, static_cast<uint64_t>(args.seed))};
}

// One of the recognition experiments, by its letter.
struct Experiment {
  char letter;
  const char* title;
  semap::eval::ExperimentOutput (*run)(const std::vector<semap::eval::DescribedRun>&,
                                       const semap::eval::RecognitionOptions&);
};

// Runs the wanted ones of `experiments` on the runs.
void RunWanted(const std::vector<Experiment>& experiments, const CommonArgs& args,
               const std::vector<semap::eval::DescribedRun>& runs, const semap::eval::RecognitionOptions& options,
               Outputs& outputs) {
  for (const Experiment& e : experiments) {
    if (!Wants(args, e.letter)) continue;
    std::cerr << "(" << e.letter << ") " << e.title << "...\n";
    outputs.push_back(e.run(runs, options));
  }
}

// Experiments a and b on the spiral runs, c to f on the approach runs.
absl::StatusOr<Outputs> RunRecognition(const std::map<std::string, std::string>& values, const CommonArgs& args,
                                       RunRecorder& recorder) {
  const semap::eval::RecognitionOptions options{static_cast<int>(args.trials), static_cast<uint64_t>(args.seed),
                                                values.at("modality-similarity")};
  if (!semap::MakeGraphSimilarity(options.modality_similarity)) {
    return BadFlag("unknown --modality-similarity " + options.modality_similarity);
  }
  Outputs outputs;
  if (Wants(args, 'a') || Wants(args, 'b')) {
    auto spiral = recorder.Record(semap::sim::ScenarioKind::kSpiral, args.spiral_runs,
                                  {semap::DescriptorType::kPpld, semap::DescriptorType::kTld}, "spiral");
    if (!spiral.ok()) return spiral.status();
    RunWanted({{'a', "dictionary thresholds", semap::eval::ThresholdExperiment},
               {'b', "trajectory length", semap::eval::TrajectoryLengthExperiment}},
              args, *spiral, options, outputs);
  }
  if (args.experiments.find_first_of("cdef") == std::string::npos) return outputs;
  auto approach = recorder.Approach();
  if (!approach.ok()) return approach.status();
  RunWanted({{'c', "bag- against graph-of-views", semap::eval::ModelExperiment},
             {'d', "similarity functions", semap::eval::SimilarityExperiment},
             {'e', "merging labelled models", semap::eval::MergingExperiment},
             {'f', "descriptor types (Table 5.5)", semap::eval::ModalityExperiment}},
            args, *approach, options, outputs);
  return outputs;
}

absl::StatusOr<Outputs> RunSuite(const std::string& suite, const std::map<std::string, std::string>& values,
                                 const CommonArgs& args, std::map<std::string, double>& headline) {
  if (suite == "clustering-sim") return RunClusteringSim(values, args.seed);
  if (suite == "live") return RunLive(values, args.seed, args.rate);
  if (suite == "localisation") return RunLocalisation(values, args.seed, args.rate);
  RunRecorder recorder(values, args, headline);
  if (suite == "clustering") return RunClustering(values, args, recorder);
  return RunRecognition(values, args, recorder);
}

// A bad argument is a usage error (2); anything else failed while running (1).
int Failure(const absl::Status& status) {
  if (status.code() == absl::StatusCode::kInvalidArgument) return Usage(std::string(status.message()));
  std::cerr << "semap-eval: " << status.message() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  absl::StatusOr<semap::flags::ParsedFlags> parsed =
      EvalFlagSet().Parse(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.ok()) return Usage(std::string(parsed.status().message()));
  if (parsed->help) {
    std::cout << EvalFlagSet().Help();
    return 0;
  }
  std::map<std::string, std::string> values;
  for (const semap::flags::Flag& f : EvalFlags()) {
    if (!f.value.empty()) values[f.name] = parsed->Get(f.name, f.fallback);
  }
  const std::vector<std::string>& words = parsed->positional;
  const std::set<std::string> suites{"recognition", "clustering-sim", "clustering", "live", "localisation"};
  if (words.size() != 1 || !suites.contains(words[0])) {
    return Usage("name one suite: recognition, clustering-sim, clustering, live or localisation");
  }
  absl::StatusOr<CommonArgs> args = ParseCommon(values);
  if (!args.ok()) return Usage(std::string(args.status().message()));
  std::error_code error;
  std::filesystem::create_directories(values["out"], error);
  if (error) return Usage("cannot create " + values["out"] + ": " + error.message());

  const auto start = std::chrono::steady_clock::now();
  std::map<std::string, double> headline;
  absl::StatusOr<Outputs> outputs = RunSuite(words[0], values, *args, headline);
  if (!outputs.ok()) return Failure(outputs.status());
  for (const semap::eval::ExperimentOutput& o : *outputs) {
    if (absl::Status s = semap::eval::WriteExperiment(o, values["out"]); !s.ok()) {
      std::cerr << "semap-eval: " << s.message() << "\n";
      return 1;
    }
    for (const auto& [key, value] : o.headline) headline[key] = value;
    std::cerr << "wrote " << values["out"] << "/" << o.name << ".csv\n";
  }
  headline["trials"] = static_cast<double>(args->trials);
  headline["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << Json(headline) << std::endl;
  return 0;
}

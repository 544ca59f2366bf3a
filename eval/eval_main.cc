// semap-eval: reproduces the thesis's experiments on the simulator, writes CSV tables and
// PNG figures into an output folder, and prints one JSON line of headline numbers last.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "eval/described_runs.h"
#include "eval/recognition_dataset.h"
#include "eval/recognition_experiments.h"

namespace {

constexpr char kUsage[] = R"(usage: semap-eval recognition [options]

Reproduces the laser recognition experiments of the thesis (chapters 4 and 5) on the
simulator's lab: spiral runs for (a) dictionary thresholds, Table 4.1, and (b) recognition
against trajectory length, Figure 4.7; approach-and-circle runs for (c) bag- against
graph-of-views, Tables 5.3 and 5.4, (d) every similarity function, Table 5.6, and
(e) merging labelled models, Table 5.7. Writes <name>.csv and <name>_<k>.png per
experiment into the output folder; progress goes to stderr, and the last line on stdout
is one JSON object of headline numbers.

options:
  --out DIR            output folder (default: eval-out), created if missing
  --trials N           random dictionaries and splits per experiment (default: 10)
  --seed N             seed of the simulator and the trials (default: 1)
  --laser-rate HZ      simulated laser rate (default: 10)
  --spiral-runs N      spirals per object (default: 4)
  --approach-runs N    approach-and-circle runs per object (default: 6)
  --objects A,B,...    catalogue types to record (default: every movable type but the person)
  --experiments LIST   letters of the experiments to run (default: abcde)
  --help               show this text
)";

int Usage(const std::string& problem) {
  std::cerr << "semap-eval: " << problem << "\n\nsee semap-eval --help\n";
  return 2;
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

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> words;
  std::map<std::string, std::string> values = {{"out", "eval-out"},         {"trials", "10"},      {"seed", "1"},
                                               {"laser-rate", "10"},        {"spiral-runs", "4"},  {"approach-runs", "6"},
                                               {"objects", ""},             {"experiments", "abcde"}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg.rfind("--", 0) == 0) {
      const std::string name = arg.substr(2);
      if (!values.contains(name)) return Usage("unknown option " + arg);
      if (i + 1 >= argc) return Usage(arg + " needs a value");
      values[name] = argv[++i];
    } else {
      words.push_back(arg);
    }
  }
  if (words.size() != 1 || words[0] != "recognition") return Usage("the one experiment suite is 'recognition'");
  long trials = 0, seed = 0, rate = 0, spiral_runs = 0, approach_runs = 0;
  if (!ParseCount(values["trials"], 1, 1000, trials)) return Usage("--trials must be 1 to 1000");
  if (!ParseCount(values["seed"], 0, 1L << 40, seed)) return Usage("--seed must be a non-negative number");
  if (!ParseCount(values["laser-rate"], 1, 100, rate)) return Usage("--laser-rate must be 1 to 100 Hz");
  if (!ParseCount(values["spiral-runs"], 2, 20, spiral_runs)) return Usage("--spiral-runs must be 2 to 20");
  if (!ParseCount(values["approach-runs"], 2, 12, approach_runs)) return Usage("--approach-runs must be 2 to 12");
  const std::string experiments = values["experiments"];
  if (experiments.empty() || experiments.find_first_not_of("abcde") != std::string::npos) {
    return Usage("--experiments takes letters of abcde");
  }
  std::error_code error;
  std::filesystem::create_directories(values["out"], error);
  if (error) return Usage("cannot create " + values["out"] + ": " + error.message());

  const auto start = std::chrono::steady_clock::now();
  semap::eval::DatasetOptions dataset;
  dataset.laser_rate_hz = static_cast<double>(rate);
  dataset.seed = static_cast<uint64_t>(seed);
  if (!values["objects"].empty()) dataset.object_types = absl::StrSplit(values["objects"], ',');
  const semap::eval::RecognitionOptions options{static_cast<int>(trials), static_cast<uint64_t>(seed)};
  std::map<std::string, double> headline;
  std::vector<semap::eval::ExperimentOutput> outputs;

  auto record = [&](semap::sim::ScenarioKind kind, long runs, const std::vector<semap::DescriptorType>& types,
                    const std::string& name) -> absl::StatusOr<std::vector<semap::eval::DescribedRun>> {
    dataset.kind = kind;
    dataset.runs_per_object = static_cast<int>(runs);
    absl::StatusOr<std::vector<semap::eval::RecordedRun>> recorded =
        semap::eval::RecordRuns(dataset, [&](int d, int t) { Progress("simulating " + name + " runs", d, t); });
    if (!recorded.ok()) return recorded.status();
    std::size_t views = 0;
    for (const auto& r : *recorded) views += r.views.size();
    std::cerr << name << ": " << recorded->size() << " runs, " << views << " laser views\n";
    headline[name + "_views"] = static_cast<double>(views);
    return semap::eval::DescribeRuns(*recorded, types, [&](int d, int t) { Progress("describing " + name + " views", d, t); });
  };

  if (experiments.find_first_of("ab") != std::string::npos) {
    auto spiral = record(semap::sim::ScenarioKind::kSpiral, spiral_runs,
                         {semap::DescriptorType::kPpld, semap::DescriptorType::kTld}, "spiral");
    if (!spiral.ok()) return Usage(std::string(spiral.status().message()));
    if (experiments.find('a') != std::string::npos) {
      std::cerr << "(a) dictionary thresholds...\n";
      outputs.push_back(semap::eval::ThresholdExperiment(*spiral, options));
    }
    if (experiments.find('b') != std::string::npos) {
      std::cerr << "(b) trajectory length...\n";
      outputs.push_back(semap::eval::TrajectoryLengthExperiment(*spiral, options));
    }
  }
  if (experiments.find_first_of("cde") != std::string::npos) {
    auto approach = record(semap::sim::ScenarioKind::kApproach, approach_runs,
                           {semap::DescriptorType::kTld, semap::DescriptorType::kSize}, "approach");
    if (!approach.ok()) return Usage(std::string(approach.status().message()));
    if (experiments.find('c') != std::string::npos) {
      std::cerr << "(c) bag- against graph-of-views...\n";
      outputs.push_back(semap::eval::ModelExperiment(*approach, options));
    }
    if (experiments.find('d') != std::string::npos) {
      std::cerr << "(d) similarity functions...\n";
      outputs.push_back(semap::eval::SimilarityExperiment(*approach, options));
    }
    if (experiments.find('e') != std::string::npos) {
      std::cerr << "(e) merging labelled models...\n";
      outputs.push_back(semap::eval::MergingExperiment(*approach, options));
    }
  }
  for (const semap::eval::ExperimentOutput& o : outputs) {
    if (absl::Status s = semap::eval::WriteExperiment(o, values["out"]); !s.ok()) {
      std::cerr << "semap-eval: " << s.message() << "\n";
      return 1;
    }
    for (const auto& [key, value] : o.headline) headline[key] = value;
    std::cerr << "wrote " << values["out"] << "/" << o.name << ".csv\n";
  }
  headline["trials"] = static_cast<double>(trials);
  headline["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << Json(headline) << std::endl;
  return 0;
}

#include "eval/described_runs.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <thread>

#include "core/description/laser_descriptors.h"
#include "core/recognition/track_modeller.h"
#include "core/recognition/view_filter.h"

namespace semap::eval {
namespace {

bool IsLaserType(DescriptorType t) {
  return t == DescriptorType::kPpld || t == DescriptorType::kTld || t == DescriptorType::kSize;
}

DescribedView CameraDescribed(const CameraView& camera, const std::vector<DescriptorType>& types) {
  DescribedView d;
  d.sensor = TrackModeller::kRgbdSensor;
  d.centroid = camera.centroid;
  d.odometer_m = camera.odometer_m;
  for (const Descriptor& descriptor : camera.descriptors) {
    if (std::find(types.begin(), types.end(), descriptor.type) != types.end()) d.descriptors.push_back(descriptor);
  }
  return d;
}

}  // namespace

std::vector<DescribedRun> DescribeRuns(const std::vector<RecordedRun>& runs, const std::vector<DescriptorType>& types,
                                       const std::function<void(int, int)>& progress) {
  std::vector<DescribedRun> out(runs.size());
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&] {
    for (std::size_t r = next++; r < runs.size(); r = next++) {
      out[r].subject = runs[r].subject;
      std::size_t camera = 0;
      for (std::size_t k = 0; k < runs[r].views.size(); ++k) {
        for (; camera < runs[r].camera_views.size() && runs[r].camera_views[camera].after_laser_views == k; ++camera) {
          out[r].views.push_back(CameraDescribed(runs[r].camera_views[camera], types));
        }
        const LaserView& v = runs[r].views[k];
        DescribedView d;
        d.centroid = v.centroid;
        d.odometer_m = v.odometer_m;
        for (DescriptorType t : types) {
          if (!IsLaserType(t)) continue;
          std::optional<Descriptor> descriptor = t == DescriptorType::kPpld  ? ComputePpld(v.points)
                                                 : t == DescriptorType::kTld ? ComputeTld(v.points)
                                                                             : ComputeSize(v.points);
          if (descriptor) d.descriptors.push_back(std::move(*descriptor));
        }
        out[r].views.push_back(std::move(d));
      }
      for (; camera < runs[r].camera_views.size(); ++camera) {
        out[r].views.push_back(CameraDescribed(runs[r].camera_views[camera], types));
      }
      const std::size_t finished = ++done;
      // Every eighth run, and the last to finish, so that the progress line ends.
      if (progress && (r % 8 == 0 || finished == runs.size())) {
        progress(static_cast<int>(finished), static_cast<int>(runs.size()));
      }
    }
  };
  std::thread helper(work);
  work();
  helper.join();
  return out;
}

WordedRuns LearnWords(const std::vector<DescribedRun>& runs, const std::vector<DescriptorType>& types,
                      const std::vector<double>& thresholds, std::mt19937_64& rng) {
  std::vector<OnlineDictionary> dictionaries;
  for (std::size_t k = 0; k < types.size(); ++k) dictionaries.emplace_back(OnlineDictionary::Options{types[k], thresholds[k]});
  WordedRuns out;
  out.words.resize(runs.size());
  std::vector<std::pair<std::size_t, std::size_t>> order;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    out.words[r].resize(runs[r].views.size());
    for (std::size_t v = 0; v < runs[r].views.size(); ++v) order.emplace_back(r, v);
  }
  std::shuffle(order.begin(), order.end(), rng);
  for (const auto& [r, v] : order) {
    for (const Descriptor& d : runs[r].views[v].descriptors) {
      const auto k = static_cast<std::size_t>(std::find(types.begin(), types.end(), d.type) - types.begin());
      if (k == types.size()) continue;
      out.words[r][v].push_back({d.type, dictionaries[k].Learn(d.values)});
    }
  }
  for (const OnlineDictionary& d : dictionaries) out.dictionary_sizes.push_back(d.size());
  return out;
}

RunModels BuildModels(const DescribedRun& run, const std::vector<std::vector<Word>>& words, double from_m, double to_m) {
  RunModels models;
  std::map<int, ViewFilter> filters;  // per sensor, as the live modeller
  GraphOfViewsBuilder builder;
  for (std::size_t v = 0; v < run.views.size(); ++v) {
    const DescribedView& view = run.views[v];
    if (view.odometer_m < from_m || view.odometer_m > to_m || words[v].empty()) continue;
    if (!filters.try_emplace(view.sensor, ViewFilter::Options{}).first->second.Accept(words[v], view.centroid)) continue;
    ++models.views;
    for (const Word& w : words[v]) models.bag.Add(w);
    builder.AddFrame(view.sensor, words[v]);
  }
  models.graph = builder.graph();
  return models;
}

}  // namespace semap::eval

#ifndef SEMAP_CORE_DESCRIPTION_DESCRIPTOR_H_
#define SEMAP_CORE_DESCRIPTION_DESCRIPTOR_H_

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace semap {

// The kinds of view descriptor (thesis 4.3 and 5.4.1). Each has its own dictionary; a
// graph-of-views node is a (type, word) pair. The RGB-D types are named here so that the
// wire, the store and the models know them before their extractors exist.
enum class DescriptorType : int {
  kPpld = 0,     // pair-of-points laser descriptor, 4.3.1
  kTld = 1,      // triangle laser descriptor, 4.3.2
  kSize = 2,     // longest distance between two points of a laser view, 5.4.1
  kSurflet = 3,  // RGB-D shape (3.3.2)
  kTbgr = 4,     // RGB-D contrast (3.3.2)
  kColour = 5,   // RGB-D colour-opponent histogram (5.4.1)
};
inline constexpr int kDescriptorTypeCount = 6;

// "ppld", "tld", "size", "surflet", "tbgr", "colour": the names the store, the CLI and
// the evaluation use.
std::string DescriptorTypeName(DescriptorType type);
std::optional<DescriptorType> ParseDescriptorType(const std::string& name);

// How two descriptors of a type are compared: histograms with the symmetric chi-square
// (4.1); the size by the absolute difference in metres, and the colour-opponent
// histogram by the sum of absolute differences (in [0, 2]), which is what Table 5.2's
// colour thresholds of 0.5 and 1.5 can only mean: the chi-square never exceeds 1.
enum class DescriptorMetric { kSymmetricChiSquare, kAbsoluteDifference };
DescriptorMetric MetricOf(DescriptorType type);

struct Descriptor {
  DescriptorType type = DescriptorType::kTld;
  std::vector<float> values;
};

// The symmetric chi-square distance of thesis equation 4.1, 1/2 sum (a-b)^2/(a+b), bins
// where both are 0 skipped. For histograms that each sum to 1 it lies in [0, 1].
double SymmetricChiSquare(const std::vector<float>& a, const std::vector<float>& b);

// The distance `MetricOf(type)` names. Descriptors of different lengths are infinitely far.
double DescriptorDistance(DescriptorType type, const std::vector<float>& a, const std::vector<float>& b);

// As DescriptorDistance, but it may stop as soon as the distance exceeds `bound` and then
// returns any value above it: the dictionary's nearest-word search needs no more.
double DescriptorDistanceBounded(DescriptorType type, const std::vector<float>& a, const std::vector<float>& b,
                                 double bound);

// Histogram helpers the descriptors share (inline: the RGB-D library uses them without
// linking the core).
// The bin of `value` among `bins` equal bins over [low, high]; values beyond fall in the
// end bins.
inline int HistogramBin(double value, double low, double high, int bins) {
  const int b = static_cast<int>(std::floor((value - low) / (high - low) * bins));
  return std::clamp(b, 0, bins - 1);
}
// Scales a histogram to sum 1 (an empty one stays as it is).
inline void NormaliseToOne(std::vector<float>& histogram) {
  double sum = 0.0;
  for (float v : histogram) sum += v;
  if (sum <= 0.0) return;
  for (float& v : histogram) v = static_cast<float>(v / sum);
}

}  // namespace semap

#endif  // SEMAP_CORE_DESCRIPTION_DESCRIPTOR_H_

#include "core/description/descriptor.h"

#include <array>
#include <cmath>
#include <limits>

namespace semap {
namespace {

constexpr std::array<const char*, kDescriptorTypeCount> kNames = {"ppld", "tld", "size", "surflet", "tbgr", "colour"};

}  // namespace

std::string DescriptorTypeName(DescriptorType type) { return kNames[static_cast<int>(type)]; }

std::optional<DescriptorType> ParseDescriptorType(const std::string& name) {
  for (int i = 0; i < kDescriptorTypeCount; ++i) {
    if (name == kNames[i]) return static_cast<DescriptorType>(i);
  }
  return std::nullopt;
}

DescriptorMetric MetricOf(DescriptorType type) {
  return type == DescriptorType::kSize || type == DescriptorType::kColour ? DescriptorMetric::kAbsoluteDifference
                                                                          : DescriptorMetric::kSymmetricChiSquare;
}

double SymmetricChiSquare(const std::vector<float>& a, const std::vector<float>& b) {
  return DescriptorDistanceBounded(DescriptorType::kTld, a, b, std::numeric_limits<double>::infinity());
}

double DescriptorDistance(DescriptorType type, const std::vector<float>& a, const std::vector<float>& b) {
  return DescriptorDistanceBounded(type, a, b, std::numeric_limits<double>::infinity());
}

double DescriptorDistanceBounded(DescriptorType type, const std::vector<float>& a, const std::vector<float>& b,
                                 double bound) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  if (MetricOf(type) == DescriptorMetric::kAbsoluteDifference) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(static_cast<double>(a[i]) - b[i]);
    return sum;
  }
  // Every term is non-negative, so the partial sum only grows: once past twice the bound
  // the rest cannot bring it back.
  const double twice_bound = 2.0 * bound;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double s = static_cast<double>(a[i]) + b[i];
    if (s <= 0.0) continue;
    const double d = static_cast<double>(a[i]) - b[i];
    sum += d * d / s;
    if ((i & 15) == 15 && sum > twice_bound) break;
  }
  return 0.5 * sum;
}

}  // namespace semap

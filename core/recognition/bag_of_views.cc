#include "core/recognition/bag_of_views.h"

#include <algorithm>

namespace semap {

double HistogramIntersection(const BagOfViews& a, const BagOfViews& b) {
  if (a.total_ == 0 || b.total_ == 0) return 0.0;
  double sum = 0.0;
  auto i = a.counts_.begin();
  auto j = b.counts_.begin();
  while (i != a.counts_.end() && j != b.counts_.end()) {
    if (i->first < j->first) {
      ++i;
    } else if (j->first < i->first) {
      ++j;
    } else {
      sum += std::min(static_cast<double>(i->second) / a.total_, static_cast<double>(j->second) / b.total_);
      ++i;
      ++j;
    }
  }
  return sum;
}

}  // namespace semap

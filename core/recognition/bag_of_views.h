#ifndef SEMAP_CORE_RECOGNITION_BAG_OF_VIEWS_H_
#define SEMAP_CORE_RECOGNITION_BAG_OF_VIEWS_H_

#include <map>

#include "core/recognition/word.h"

namespace semap {

// The bag-of-views model of thesis 4.3.4: how often each word was seen in a track.
class BagOfViews {
 public:
  void Add(const Word& w) {
    ++counts_[w];
    ++total_;
  }
  const std::map<Word, int>& counts() const { return counts_; }
  int total() const { return total_; }

  // Histogram intersection (thesis 4.2) of the two bags, each normalised by its number of
  // elements: 1 for identical distributions, 0 for disjoint ones.
  friend double HistogramIntersection(const BagOfViews& a, const BagOfViews& b);

 private:
  std::map<Word, int> counts_;
  int total_ = 0;
};

double HistogramIntersection(const BagOfViews& a, const BagOfViews& b);

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_BAG_OF_VIEWS_H_

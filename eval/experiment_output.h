#ifndef SEMAP_EVAL_EXPERIMENT_OUTPUT_H_
#define SEMAP_EVAL_EXPERIMENT_OUTPUT_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace semap::eval {

// A CSV table.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// A confusion matrix: rows are the true labels, columns the answers. With column_labels
// set it is any count matrix by label (drawn the same way, without a rate).
struct Confusion {
  std::string title;
  std::vector<std::string> labels;
  std::vector<std::string> column_labels;  // empty: the same as labels (a confusion matrix)
  std::vector<std::vector<int>> counts;
  std::vector<int> unanswered;  // per true label: no model scored above 0 (a miss)
  Confusion() = default;
  Confusion(std::string t, std::vector<std::string> l)
      : title(std::move(t)),
        labels(std::move(l)),
        counts(labels.size(), std::vector<int>(labels.size(), 0)),
        unanswered(labels.size(), 0) {}
  // `answer` -1: no answer.
  void Add(int truth, int answer) {
    if (answer < 0) {
      ++unanswered[truth];
    } else {
      ++counts[truth][answer];
    }
  }
  double Rate() const;
  int Total() const;
};

// Lines of (x, y) points on one plot.
struct Curves {
  std::string title, x_label, y_label;
  std::vector<std::string> names;
  std::vector<std::vector<std::pair<double, double>>> lines;
  double y_max = 1.0;        // the top of the y axis; 0: the largest value plotted
  bool y_percent = true;     // label the y axis 0-100 (values are fractions)
};

// What one experiment produced: `name`.csv, `name`_<k>.png per confusion and curve, and
// headline numbers for the final JSON line.
struct ExperimentOutput {
  std::string name;
  Table table;
  std::vector<Confusion> confusions;
  std::vector<Curves> curves;
  std::map<std::string, double> headline;
};

// part / whole, 0 when whole is 0.
inline double Share(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0.0; }

// headline[prefix + "_min"], "_mean" and "_max" of the values (one per seed); none when empty.
void AddMinMeanMax(const std::string& prefix, const std::vector<double>& values,
                   std::map<std::string, double>& headline);

// Writes the CSV and the PNG figures of `output` into `folder`.
absl::Status WriteExperiment(const ExperimentOutput& output, const std::string& folder);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_EXPERIMENT_OUTPUT_H_

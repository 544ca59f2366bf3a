#include "eval/experiment_output.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace semap::eval {

double Confusion::Rate() const {
  int correct = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) correct += counts[i][i];
  const int total = Total();
  return total == 0 ? 0.0 : static_cast<double>(correct) / total;
}

int Confusion::Total() const {
  int total = 0;
  for (const auto& row : counts) {
    for (int c : row) total += c;
  }
  for (int u : unanswered) total += u;
  return total;
}

namespace {

absl::Status WriteCsv(const Table& table, const std::string& path) {
  std::ofstream out(path);
  if (!out) return absl::UnavailableError(absl::StrCat("cannot write ", path));
  out << absl::StrJoin(table.header, ",") << "\n";
  for (const auto& row : table.rows) out << absl::StrJoin(row, ",") << "\n";
  return out ? absl::OkStatus() : absl::DataLossError(absl::StrCat("writing ", path, " failed"));
}

// Each row normalised by its total, drawn in grey levels (black = all answers there),
// with the labels along both axes.
cv::Mat DrawConfusion(const Confusion& c) {
  const std::vector<std::string>& columns = c.column_labels.empty() ? c.labels : c.column_labels;
  const int rows = static_cast<int>(c.labels.size()), cols = static_cast<int>(columns.size());
  const int cell = 22, left = 150, top = 40;
  cv::Mat image(top + rows * cell + 150, std::max(left + cols * cell + 20, 420), CV_8UC3, cv::Scalar(255, 255, 255));
  int largest = 1;
  for (const auto& row : c.counts) {
    for (int v : row) largest = std::max(largest, v);
  }
  for (int i = 0; i < rows; ++i) {
    int row_total = c.unanswered.empty() ? 0 : c.unanswered[i];
    for (int v : c.counts[i]) row_total += v;
    for (int j = 0; j < cols; ++j) {
      // A confusion matrix is shaded by the share of its row; a count matrix by the count.
      const double share = !c.column_labels.empty() ? static_cast<double>(c.counts[i][j]) / largest
                           : row_total == 0        ? 0.0
                                                   : static_cast<double>(c.counts[i][j]) / row_total;
      const int grey = static_cast<int>(255 * (1.0 - share));
      const cv::Rect box(left + j * cell, top + i * cell, cell, cell);
      cv::rectangle(image, box, cv::Scalar(grey, grey, grey), cv::FILLED);
      cv::rectangle(image, box, cv::Scalar(200, 200, 200), 1);
      if (!c.column_labels.empty() && c.counts[i][j] > 0) {
        cv::putText(image, absl::StrCat(c.counts[i][j]), {box.x + 5, box.y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    grey < 128 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1);
      }
    }
    cv::putText(image, c.labels[i], {4, top + i * cell + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  }
  // Column labels, written vertically: drawn on a strip turned a quarter anticlockwise, so
  // its top row becomes the left column and its right edge the top; each label is written
  // right-aligned, ending next to the matrix.
  cv::Mat strip(cell * cols, 146, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int j = 0; j < cols; ++j) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(columns[j], cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline);
    cv::putText(strip, columns[j], {strip.cols - 4 - text.width, j * cell + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1);
  }
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  rotated.copyTo(image(cv::Rect(left, top + rows * cell + 2, rotated.cols, rotated.rows)));
  const std::string title =
      c.column_labels.empty() ? absl::StrCat(c.title, ": ", std::lround(1000 * c.Rate()) / 10.0, " %") : c.title;
  cv::putText(image, title, {4, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
  return image;
}

cv::Mat DrawCurves(const Curves& curves) {
  const int width = 640, height = 420, left = 60, bottom = 50, top = 40, right = 150;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double x_max = 0.0;
  for (const auto& line : curves.lines) {
    for (const auto& [x, y] : line) x_max = std::max(x_max, x);
  }
  if (x_max <= 0.0) x_max = 1.0;
  double y_max = curves.y_max;
  if (y_max <= 0.0) {
    for (const auto& line : curves.lines) {
      for (const auto& [x, y] : line) y_max = std::max(y_max, y);
    }
    if (y_max <= 0.0) y_max = 1.0;
  }
  auto at = [&](double x, double y) {
    return cv::Point(left + static_cast<int>((width - left - right) * x / x_max),
                     height - bottom - static_cast<int>((height - bottom - top) * std::clamp(y / y_max, 0.0, 1.0)));
  };
  cv::line(image, at(0, 0), at(x_max, 0), cv::Scalar(0, 0, 0));
  cv::line(image, at(0, 0), at(0, 1), cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 5; ++k) {
    const double y = y_max * k / 5;
    const std::string label = curves.y_percent ? absl::StrCat(std::lround(100 * y)) : absl::StrCat(std::lround(y));
    cv::putText(image, label, at(0, y) + cv::Point(-40, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  for (int k = 0; k <= 4; ++k) {
    const double x = x_max * k / 4;
    cv::putText(image, absl::StrCat(std::lround(x * 10) / 10.0), at(x, 0) + cv::Point(-8, 18), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0));
  }
  const cv::Scalar colours[] = {{0, 0, 220}, {0, 160, 0}, {200, 0, 0}, {200, 0, 200}, {200, 200, 0}, {0, 200, 220}, {90, 90, 90}};
  for (std::size_t i = 0; i < curves.lines.size(); ++i) {
    const cv::Scalar colour = colours[i % 7];
    for (std::size_t k = 1; k < curves.lines[i].size(); ++k) {
      cv::line(image, at(curves.lines[i][k - 1].first, curves.lines[i][k - 1].second),
               at(curves.lines[i][k].first, curves.lines[i][k].second), colour, 2, cv::LINE_AA);
    }
    cv::putText(image, curves.names[i], {width - right + 10, top + 20 * static_cast<int>(i + 1)},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1);
  }
  cv::putText(image, curves.title, {left + 70, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0));
  cv::putText(image, curves.x_label, {width / 2 - 60, height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  cv::putText(image, curves.y_label, {4, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  return image;
}

}  // namespace

void AddMinMeanMax(const std::string& prefix, const std::vector<double>& values,
                   std::map<std::string, double>& headline) {
  if (values.empty()) return;
  double low = 1e300, high = -1e300, sum = 0;
  for (double v : values) {
    low = std::min(low, v);
    high = std::max(high, v);
    sum += v;
  }
  headline[prefix + "_min"] = low;
  headline[prefix + "_mean"] = sum / static_cast<double>(values.size());
  headline[prefix + "_max"] = high;
}

absl::Status WriteExperiment(const ExperimentOutput& output, const std::string& folder) {
  if (absl::Status s = WriteCsv(output.table, absl::StrCat(folder, "/", output.name, ".csv")); !s.ok()) return s;
  int figure = 0;
  auto write = [&](const cv::Mat& image) -> absl::Status {
    const std::string path = absl::StrCat(folder, "/", output.name, "_", ++figure, ".png");
    if (!cv::imwrite(path, image)) return absl::UnavailableError(absl::StrCat("cannot write ", path));
    return absl::OkStatus();
  };
  for (const Confusion& c : output.confusions) {
    if (absl::Status s = write(DrawConfusion(c)); !s.ok()) return s;
  }
  for (const Curves& c : output.curves) {
    if (absl::Status s = write(DrawCurves(c)); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace semap::eval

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
  const int n = static_cast<int>(c.labels.size());
  const int cell = 22, left = 150, top = 40;
  cv::Mat image(top + n * cell + 150, left + n * cell + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    int row_total = c.unanswered[i];
    for (int v : c.counts[i]) row_total += v;
    for (int j = 0; j < n; ++j) {
      const double share = row_total == 0 ? 0.0 : static_cast<double>(c.counts[i][j]) / row_total;
      const int grey = static_cast<int>(255 * (1.0 - share));
      cv::rectangle(image, cv::Rect(left + j * cell, top + i * cell, cell, cell), cv::Scalar(grey, grey, grey), cv::FILLED);
      cv::rectangle(image, cv::Rect(left + j * cell, top + i * cell, cell, cell), cv::Scalar(200, 200, 200), 1);
    }
    cv::putText(image, c.labels[i], {4, top + i * cell + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  }
  // Column labels, written vertically: drawn on a rotated strip.
  cv::Mat strip(cell * n, 146, CV_8UC3, cv::Scalar(255, 255, 255));
  // Turned a quarter anticlockwise, the strip's top row becomes the left column and its
  // right edge the top: so each label is written right-aligned, ending next to the matrix.
  for (int j = 0; j < n; ++j) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(c.labels[j], cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline);
    cv::putText(strip, c.labels[j], {strip.cols - 4 - text.width, j * cell + 16}, cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0), 1);
  }
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  rotated.copyTo(image(cv::Rect(left, top + n * cell + 2, rotated.cols, rotated.rows)));
  cv::putText(image, absl::StrCat(c.title, ": ", std::lround(1000 * c.Rate()) / 10.0, " %"), {4, 24},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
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
  auto at = [&](double x, double y) {
    return cv::Point(left + static_cast<int>((width - left - right) * x / x_max),
                     height - bottom - static_cast<int>((height - bottom - top) * std::clamp(y, 0.0, 1.0)));
  };
  cv::line(image, at(0, 0), at(x_max, 0), cv::Scalar(0, 0, 0));
  cv::line(image, at(0, 0), at(0, 1), cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 10; k += 2) {
    cv::putText(image, absl::StrCat(k * 10), at(0, k / 10.0) + cv::Point(-30, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  for (int k = 0; k <= 4; ++k) {
    const double x = x_max * k / 4;
    cv::putText(image, absl::StrCat(std::lround(x * 10) / 10.0), at(x, 0) + cv::Point(-8, 18), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 0, 0));
  }
  const cv::Scalar colours[] = {{0, 0, 220}, {0, 160, 0}, {200, 0, 0}, {0, 140, 200}, {160, 0, 160}};
  for (std::size_t i = 0; i < curves.lines.size(); ++i) {
    const cv::Scalar colour = colours[i % 5];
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

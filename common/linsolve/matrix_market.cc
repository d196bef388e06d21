#include "common/linsolve/matrix_market.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>
#include <utility>

namespace dnmpc::linsolve {

bool symmetricFromTriplets(int n, int entries, const int* rows, const int* cols,
                           const double* values, int base, SymmetricMatrixFile* matrix) {
  std::vector<std::pair<std::pair<int, int>, double>> lower;
  lower.reserve(static_cast<std::size_t>(entries));
  for (int e = 0; e < entries; ++e) {
    int i = rows[e] - base;
    int j = cols[e] - base;
    if (i < 0 || j < 0 || i >= n || j >= n) return false;
    if (i < j) std::swap(i, j);
    lower.push_back({{j, i}, values[e]});  // by column, then row
  }
  std::stable_sort(lower.begin(), lower.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  SymmetricMatrixFile result;
  result.n = n;
  result.info = matrix->info;
  for (std::size_t e = 0; e < lower.size(); ++e) {
    if (e > 0 && lower[e].first == lower[e - 1].first) {
      result.values.back() += lower[e].second;
      continue;
    }
    result.rows.push_back(lower[e].first.second);
    result.cols.push_back(lower[e].first.first);
    result.values.push_back(lower[e].second);
  }
  *matrix = std::move(result);
  return true;
}

void writeMatrixMarket(const SymmetricMatrixFile& matrix, std::ostream& out) {
  out << "%%MatrixMarket matrix coordinate real symmetric\n";
  for (const auto& [name, value] : matrix.info) out << "% dnmpc " << name << " " << value << "\n";
  out << matrix.n << " " << matrix.n << " " << matrix.values.size() << "\n";
  char line[96];
  for (std::size_t e = 0; e < matrix.values.size(); ++e) {
    std::snprintf(line, sizeof line, "%d %d %.17g\n", matrix.rows[e] + 1, matrix.cols[e] + 1,
                  matrix.values[e]);
    out << line;
  }
}

bool readMatrixMarket(std::istream& in, SymmetricMatrixFile* matrix, std::string* error) {
  std::string line;
  if (!std::getline(in, line)) {
    *error = "empty file";
    return false;
  }
  std::istringstream banner(line);
  std::string head, object, format, field, symmetry;
  banner >> head >> object >> format >> field >> symmetry;
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  if (head != "%%MatrixMarket" || lower(object) != "matrix" || lower(format) != "coordinate" ||
      lower(field) != "real" || lower(symmetry) != "symmetric") {
    *error = "not a coordinate real symmetric Matrix Market file: " + line;
    return false;
  }
  SymmetricMatrixFile result;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] != '%') break;
    std::istringstream comment(line.substr(1));
    std::string tag, name, value;
    comment >> tag >> name;
    std::getline(comment >> std::ws, value);
    if (tag == "dnmpc" && !name.empty()) result.info[name] = value;
  }
  std::istringstream size_line(line);
  long long rows = 0, cols = 0, entries = 0;
  // A lower triangle holds at most n (n + 1) / 2 entries; more is a corrupt header (and the
  // vectors grow with what is read, not with what the header claims).
  if (!(size_line >> rows >> cols >> entries) || rows != cols || rows < 0 || entries < 0 ||
      rows > 0x7fffffff || entries > 0x7fffffff || entries > rows * (rows + 1) / 2) {
    *error = "bad size line: " + line;
    return false;
  }
  result.n = static_cast<int>(rows);
  for (long long e = 0; e < entries; ++e) {
    long long i = 0, j = 0;
    double value = 0.0;
    if (!(in >> i >> j >> value)) {
      *error = "entry " + std::to_string(e + 1) + " of " + std::to_string(entries) + " missing";
      return false;
    }
    if (i < 1 || j < 1 || i > rows || j > rows || i < j) {
      *error = "entry " + std::to_string(e + 1) + " outside the lower triangle";
      return false;
    }
    result.rows.push_back(static_cast<int>(i - 1));
    result.cols.push_back(static_cast<int>(j - 1));
    result.values.push_back(value);
  }
  *matrix = std::move(result);
  return true;
}

}  // namespace dnmpc::linsolve

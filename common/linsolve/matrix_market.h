// Matrix Market "coordinate real symmetric" files for captured KKT matrices: the lower triangle
// with 1-based indices, plus named values in comment lines "% dnmpc NAME VALUE" (the barrier
// parameter, the inertia Ipopt expected, where the matrix comes from). Pure std.
#pragma once

#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace dnmpc::linsolve {

// A symmetric matrix by the triplets of its lower triangle (0-based, rows[e] >= cols[e], no
// duplicates; explicit zeros are kept, since a stored zero diagonal is part of the pattern).
struct SymmetricMatrixFile {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  std::map<std::string, std::string> info;  // "% dnmpc NAME VALUE" lines, in name order
};

// Sums duplicates and moves upper-triangle entries to the lower one. Indices from `base`.
// Returns false when an index is out of range.
bool symmetricFromTriplets(int n, int entries, const int* rows, const int* cols,
                           const double* values, int base, SymmetricMatrixFile* matrix);

// Writes the header, the info lines, the size line and the entries (values with 17 significant
// digits, so that reading gives back the same doubles).
void writeMatrixMarket(const SymmetricMatrixFile& matrix, std::ostream& out);

// Reads what writeMatrixMarket writes (and any "coordinate real symmetric" file). Returns false
// with a message on a malformed file.
bool readMatrixMarket(std::istream& in, SymmetricMatrixFile* matrix, std::string* error);

}  // namespace dnmpc::linsolve

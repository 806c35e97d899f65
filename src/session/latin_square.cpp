#include "cybercue/session/latin_square.h"

#include <algorithm>

#include "cybercue/error.h"

namespace cybercue::session {

std::vector<std::vector<int>> WilliamsSquare(int n) {
  if (n < 1) throw InputError("Latin square: need at least one condition");
  // First row: 0, 1, n-1, 2, n-2, ... (alternating from the low and high end).
  std::vector<int> first;
  first.reserve(static_cast<size_t>(n));
  int lo = 0, hi = n - 1;
  first.push_back(lo++);
  for (bool take_lo = true; static_cast<int>(first.size()) < n; take_lo = !take_lo)
    first.push_back(take_lo ? lo++ : hi--);
  std::vector<std::vector<int>> rows;
  for (int r = 0; r < n; ++r) {
    std::vector<int> row(first.size());
    for (size_t j = 0; j < first.size(); ++j) row[j] = (first[j] + r) % n;
    rows.push_back(std::move(row));
  }
  if (n % 2 == 1)
    for (int r = 0; r < n; ++r) {
      std::vector<int> m = rows[static_cast<size_t>(r)];
      std::reverse(m.begin(), m.end());
      rows.push_back(std::move(m));
    }
  return rows;
}

std::vector<int> WilliamsRow(int n, int index) {
  if (index < 0) throw InputError("Latin square: negative subject index");
  const auto rows = WilliamsSquare(n);
  return rows[static_cast<size_t>(index) % rows.size()];
}

}  // namespace cybercue::session

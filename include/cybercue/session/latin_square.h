#pragma once
// Balanced Latin squares (Williams design) for the order of conditions per
// subject. For n conditions the first row is 0, 1, n-1, 2, n-2, 3, ... and row
// r adds r (mod n) to every entry. For even n those n rows are balanced: each
// condition once per row and column, and each ordered pair of adjacent
// conditions (a then b, a != b) exactly once over the n rows, so carry-over
// from one condition to the next is balanced. For odd n no n-row square can be
// balanced; the design appends the n mirrored (reversed) rows, and over the
// 2n rows each condition is twice in every column and each ordered adjacent
// pair appears exactly twice.
#include <vector>

namespace cybercue::session {

// All rows: n rows for even n, 2n for odd n (n >= 1). Entries 0..n-1.
std::vector<std::vector<int>> WilliamsSquare(int n);

// Row `index mod rows` of WilliamsSquare(n): the order of subject `index`.
std::vector<int> WilliamsRow(int n, int index);

}  // namespace cybercue::session

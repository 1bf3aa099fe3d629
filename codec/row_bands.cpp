#include "codec/row_bands.hpp"

#include <algorithm>

namespace gyrod::codec {

bool RowBands::add(int begin, int end) {
  if (end <= begin) return true;
  std::array<RowRange, kMaxBands + 1> merged{};
  int n = 0;
  RowRange added{begin, end};
  bool placed = false;
  for (int i = 0; i < count_; ++i) {
    const RowRange r = ranges_[static_cast<std::size_t>(i)];
    if (r.end < added.begin) {
      merged[static_cast<std::size_t>(n++)] = r;  // wholly before the new range
    } else if (added.end < r.begin) {
      if (!placed) merged[static_cast<std::size_t>(n++)] = added;
      placed = true;
      merged[static_cast<std::size_t>(n++)] = r;  // wholly after it
    } else {
      added = {std::min(added.begin, r.begin), std::max(added.end, r.end)};  // overlaps or touches
    }
  }
  if (!placed) merged[static_cast<std::size_t>(n++)] = added;
  if (n > kMaxBands) return false;
  std::copy_n(merged.begin(), n, ranges_.begin());
  count_ = n;
  return true;
}

bool RowBands::contains(int row) const {
  return std::any_of(ranges().begin(), ranges().end(),
                     [row](const RowRange& r) { return row >= r.begin && row < r.end; });
}

int RowBands::rows() const {
  int n = 0;
  for (const RowRange& r : ranges()) n += r.size();
  return n;
}

RowBands RowBands::clipped(int height) const {
  RowBands out;
  for (const RowRange& r : ranges()) out.add(std::max(r.begin, 0), std::min(r.end, height));
  return out;
}

bool operator==(const RowBands& a, const RowBands& b) {
  return std::equal(a.ranges().begin(), a.ranges().end(), b.ranges().begin(), b.ranges().end());
}

}  // namespace gyrod::codec

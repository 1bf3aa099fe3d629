#pragma once
// The rows of an image that a consumer reads: up to kMaxBands half-open ranges
// [begin, end), kept sorted and merged. A value type of fixed size (no allocation), so
// it can be handed around on the real-time path every frame. Empty: every row.

#include <array>
#include <span>

namespace gyrod::codec {

struct RowRange {
  int begin = 0;
  int end = 0;

  [[nodiscard]] int size() const { return end - begin; }
  [[nodiscard]] bool empty() const { return end <= begin; }
  friend bool operator==(const RowRange&, const RowRange&) = default;
};

class RowBands {
 public:
  static constexpr int kMaxBands = 4;

  /// Adds [begin, end), merged with the ranges it overlaps or touches; an empty range is
  /// ignored. False (and nothing changed) if the result would need more than kMaxBands.
  bool add(int begin, int end);
  void clear() { count_ = 0; }

  /// No range: the whole image.
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] std::span<const RowRange> ranges() const {
    return std::span<const RowRange>(ranges_.data(), static_cast<std::size_t>(count_));
  }
  [[nodiscard]] bool contains(int row) const;
  /// Rows in all ranges.
  [[nodiscard]] int rows() const;
  /// The ranges cut to [0, height); empty ranges dropped.
  [[nodiscard]] RowBands clipped(int height) const;

  friend bool operator==(const RowBands& a, const RowBands& b);

 private:
  std::array<RowRange, kMaxBands> ranges_{};
  int count_ = 0;
};

}  // namespace gyrod::codec

#pragma once
// "Did you mean": the known name nearest to a misspelt one, for the messages that
// reject an unknown key (the config's TOML tables, gyroctl north's JSON input). Each
// caller walks its own library's keys and words its own message; this is the search.

#include <cstddef>
#include <optional>
#include <string_view>

namespace gyrod::core {

/// Levenshtein distance: the fewest single-character insertions, deletions and
/// substitutions that turn `a` into `b`.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// Only a near miss is worth suggesting: a name this far away or farther is not.
inline constexpr std::size_t kNearMissDistance = 3;

/// The first of `known` nearest to `name` by `distance` (edit_distance unless given),
/// if it is a near miss; nullopt otherwise.
template <typename Names, typename Distance = std::size_t (*)(std::string_view, std::string_view)>
[[nodiscard]] std::optional<std::string_view> nearest_name(std::string_view name, const Names& known,
                                                           Distance distance = edit_distance) {
  std::optional<std::string_view> nearest;
  std::size_t best = kNearMissDistance;
  for (const auto& candidate : known) {
    const std::string_view k = candidate;
    const std::size_t d = distance(name, k);
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  return nearest;
}

}  // namespace gyrod::core

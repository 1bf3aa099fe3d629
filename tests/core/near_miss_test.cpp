// core::edit_distance and core::nearest_name: the "did you mean" of unknown keys.
#include "core/near_miss.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace gyrod::core {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("socket", "socket"), 0u);
  EXPECT_EQ(edit_distance("sockets", "socket"), 1u);          // deletion
  EXPECT_EQ(edit_distance("px_per_inc", "px_per_incr"), 1u);  // insertion
  EXPECT_EQ(edit_distance("gyri", "gyro"), 1u);               // substitution
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("sitting", "kitten"), 3u);  // symmetric
}

TEST(NearestName, SuggestsTheFirstNearMissOnly) {
  const std::vector<std::string> known{"zero_px", "px_per_incr", "sign"};
  EXPECT_EQ(nearest_name("px_per_inc", known), "px_per_incr");
  EXPECT_EQ(nearest_name("sigh", known), "sign");
  EXPECT_FALSE(nearest_name("polarity", known)) << "far from every name: no suggestion";
  EXPECT_FALSE(nearest_name("x", std::vector<std::string>{})) << "nothing known";
  // Two at the same distance: the first wins.
  EXPECT_EQ(nearest_name("ab", std::vector<std::string_view>{"ax", "xb"}), "ax");
  // Exactly kNearMissDistance edits is not a near miss, one fewer is.
  EXPECT_FALSE(nearest_name("abc", std::vector<std::string_view>{"xyz"}));
  EXPECT_EQ(nearest_name("abc", std::vector<std::string_view>{"xyc"}), "xyc");
}

TEST(NearestName, TakesTheCallersMeasure) {
  const std::vector<std::string_view> known{"latitude_deg", "alpha_s"};
  const auto prefix_is_near = [](std::string_view k, std::string_view name) {
    return name.starts_with(k) ? std::size_t{1} : edit_distance(k, name);
  };
  EXPECT_FALSE(nearest_name("latitude", known)) << "4 edits by plain edit distance";
  EXPECT_EQ(nearest_name("latitude", known, prefix_is_near), "latitude_deg");
}

}  // namespace
}  // namespace gyrod::core

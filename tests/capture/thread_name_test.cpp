// capture::name_this_thread: the name reaches the kernel (what top -H and ps -L show),
// and a name the kernel refuses is logged, never fatal.
#include "capture/thread_name.hpp"

#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

namespace gyrod::capture {
namespace {

std::string own_comm() {
  std::ifstream in("/proc/self/task/" + std::to_string(::gettid()) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

struct Named {
  std::string before;
  std::string after;
  std::vector<std::string> warnings;
};

// Names a fresh thread `name` and reads its name back from /proc, before and after.
Named name_a_thread(const char* name) {
  Named out;
  std::mutex mutex;
  const LogSink sink = [&](LogLevel level, std::string_view message) {
    const std::lock_guard lock(mutex);
    if (level == LogLevel::warning) out.warnings.emplace_back(message);
  };
  std::thread([&] {
    out.before = own_comm();
    name_this_thread(name, sink);
    out.after = own_comm();
  }).join();
  return out;
}

TEST(ThreadName, TheKernelShowsTheName) {
  const Named n = name_a_thread("gyrod-test-a");
  EXPECT_NE(n.before, "gyrod-test-a") << "a new thread is named after its creator";
  EXPECT_EQ(n.after, "gyrod-test-a");
  EXPECT_THAT(n.warnings, ::testing::IsEmpty());
}

TEST(ThreadName, TheLongestNameFitsAndALongerOneIsLoggedNotFatal) {
  const std::string longest(kMaxThreadNameChars, 'x');
  EXPECT_EQ(name_a_thread(longest.c_str()).after, longest);

  const std::string too_long = longest + "y";
  const Named n = name_a_thread(too_long.c_str());
  EXPECT_EQ(n.after, n.before) << "the thread keeps the name it inherited";
  ASSERT_EQ(n.warnings.size(), 1u);
  EXPECT_THAT(n.warnings[0], ::testing::HasSubstr("'" + too_long + "'"));
}

}  // namespace
}  // namespace gyrod::capture

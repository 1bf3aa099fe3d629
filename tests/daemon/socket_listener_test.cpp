// The socket's directory is checked like chrony does, and stale or live sockets are
// told apart.
#include "daemon/socket_listener.hpp"

#include <cstring>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "core/error.hpp"
#include "tests/daemon/temp_dir.hpp"

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

config::SocketConfig at(const std::string& path) {
  config::SocketConfig c;
  c.path = path;
  return c;
}

std::string error_of(const config::SocketConfig& c) {
  try {
    SocketListener listener(c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SocketListener, CreatesAMissingDirectoryPrivately) {
  TempDir dir;
  { SocketListener listener(at(dir / "run/gyrod.sock")); }
  struct stat st {};
  ASSERT_EQ(::stat((dir / "run").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777u, 0750u);
}

TEST(SocketListener, RefusesADirectoryOthersCanUse) {
  TempDir dir;
  ::mkdir((dir / "open").c_str(), 0700);
  ::chmod((dir / "open").c_str(), 0777);
  EXPECT_THAT(error_of(at(dir / "open/gyrod.sock")), HasSubstr("has mode 0777"));
  ::chmod((dir / "open").c_str(), 0755);
  EXPECT_THAT(error_of(at(dir / "open/gyrod.sock")), HasSubstr("chmod 0750"));
  ::chmod((dir / "open").c_str(), 0750);
  EXPECT_EQ(error_of(at(dir / "open/gyrod.sock")), "");
}

TEST(SocketListener, RefusesASymlinkedDirectory) {
  TempDir dir;
  ::mkdir((dir / "real").c_str(), 0700);
  ASSERT_EQ(::symlink((dir / "real").c_str(), (dir / "link").c_str()), 0);
  EXPECT_THAT(error_of(at(dir / "link/gyrod.sock")), HasSubstr("is not a directory"));
}

TEST(SocketListener, RefusesADirectoryOwnedBySomeoneElse) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to chown";
  TempDir dir;
  ::mkdir((dir / "theirs").c_str(), 0700);
  ASSERT_EQ(::chown((dir / "theirs").c_str(), 65534, 65534), 0);
  EXPECT_THAT(error_of(at(dir / "theirs/gyrod.sock")), HasSubstr("is owned by uid 65534"));
}

TEST(SocketListener, ReplacesAStaleSocketButNotALiveOne) {
  TempDir dir;
  const std::string path = dir / "gyrod.sock";
  {
    // A socket file nobody listens on, as a crash leaves it.
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
    ::close(fd);
  }
  SocketListener first(at(path));
  EXPECT_THAT(error_of(at(path)), HasSubstr("another gyrod is already listening"));
}

TEST(SocketListener, RefusesToReplaceAFile) {
  TempDir dir;
  std::ofstream(dir / "gyrod.sock") << "precious";
  EXPECT_THAT(error_of(at(dir / "gyrod.sock")), HasSubstr("exists and is not a socket"));
}

TEST(SocketListener, TheGroupOwnsTheSocketAndItsDirectory) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give files to another group";
  TempDir dir;
  auto c = at(dir / "run/gyrod.sock");
  c.group = "daemon";  // in Debian's base-passwd, gid 1
  SocketListener listener(c);
  struct stat socket_st {};
  struct stat dir_st {};
  ASSERT_EQ(::stat(c.path.c_str(), &socket_st), 0);
  ASSERT_EQ(::stat((dir / "run").c_str(), &dir_st), 0);
  EXPECT_EQ(socket_st.st_gid, 1u);
  EXPECT_EQ(dir_st.st_gid, 1u) << "members of the group could not reach the socket";
  EXPECT_EQ(socket_st.st_mode & 0777u, 0660u);
}

TEST(SocketListener, UnknownGroupNamesTheFix) {
  TempDir dir;
  auto c = at(dir / "gyrod.sock");
  c.group = "no-such-group-gyrod";
  EXPECT_THAT(error_of(c), HasSubstr("socket.group \"no-such-group-gyrod\" does not exist"));
}

}  // namespace
}  // namespace gyrod::daemon

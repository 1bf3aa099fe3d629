#include "tools/gyroctl/gyrod_client.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include <grp.h>
#include <poll.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "core/error.hpp"
#include "daemon/protocol.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;

std::string group_name(gid_t gid) {
  if (const group* g = ::getgrgid(gid)) return g->gr_name;
  return std::to_string(gid);
}

bool in_session_groups(gid_t gid) {
  if (::getegid() == gid) return true;
  const int n = ::getgroups(0, nullptr);
  if (n <= 0) return false;
  std::vector<gid_t> groups(static_cast<std::size_t>(n));
  const int got = ::getgroups(n, groups.data());
  return got > 0 && std::find(groups.begin(), groups.begin() + got, gid) != groups.begin() + got;
}

bool in_configured_groups(gid_t gid) {
  const passwd* user = ::getpwuid(::geteuid());
  if (user == nullptr) return false;
  int n = 64;
  std::vector<gid_t> groups(static_cast<std::size_t>(n));
  if (::getgrouplist(user->pw_name, user->pw_gid, groups.data(), &n) < 0) {
    groups.resize(static_cast<std::size_t>(n));
    if (::getgrouplist(user->pw_name, user->pw_gid, groups.data(), &n) < 0) return false;
  }
  return std::find(groups.begin(), groups.begin() + n, gid) != groups.begin() + n;
}

}  // namespace

std::string resolve_socket_path(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv(kSocketEnvironment); env != nullptr && *env != '\0') return env;
  return kDefaultSocket;
}

std::string explain_connect_error(const std::string& path, int error) {
  switch (error) {
    case ENOENT:
    case ENOTDIR:
      return "no gyrod socket at " + path +
             ": is gyrod running? (systemctl status gyrod). Another socket: --socket PATH or " + kSocketEnvironment +
             "=PATH";
    case ECONNREFUSED:
      return path + " exists but nothing listens on it: gyrod is not running or is restarting " +
             "(systemctl status gyrod; journalctl -u gyrod)";
    case EACCES:
    case EPERM: {
      struct stat st {};
      const std::string dir = std::filesystem::path(path).parent_path().string();
      if (::stat(path.c_str(), &st) != 0 && ::stat(dir.c_str(), &st) != 0) {
        return "permission denied on " + path + ": ask the admin which group may use gyrod's socket";
      }
      const std::string group = group_name(st.st_gid);
      if (in_session_groups(st.st_gid)) {
        return "permission denied on " + path + " although you are in group " + group +
               ": check the socket's mode (socket.mode in /etc/gyrod/gyrod.toml)";
      }
      if (in_configured_groups(st.st_gid)) {
        return "permission denied on " + path + ": you were added to group " + group +
               " but this session does not have it yet: log out and in again (or run newgrp " + group + ")";
      }
      return "permission denied on " + path + ": add yourself to group " + group + " (sudo adduser $USER " + group +
             ", then log out and in again)";
    }
    case EAGAIN:
      return "gyrod's socket " + path + " has too many connections waiting; try again in a moment";
    default:
      break;
  }
  return "cannot connect to " + path + ": " + std::strerror(error);
}

GyrodClient::GyrodClient(const std::string& path, std::chrono::milliseconds timeout) : path_(path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof address.sun_path) {
    throw InputError("--socket " + path + ": a socket path has 1 to " + std::to_string(sizeof address.sun_path - 1) +
                     " bytes");
  }
  std::memcpy(address.sun_path, path.data(), path.size());
  fd_ = capture::UniqueFd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd_) throw SystemError(std::string("socket(AF_UNIX): ") + std::strerror(errno), errno);
  if (::connect(fd_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int e = errno;
    throw SystemError(explain_connect_error(path, e), e);
  }
  nlohmann::json first;
  switch (read(first, timeout)) {
    case Read::record:
      break;
    case Read::timeout:
      throw SystemError("gyrod at " + path + " did not say hello within " + std::to_string(timeout.count() / 1000) +
                            " s: is it stuck? (systemctl status gyrod)",
                        ETIMEDOUT);
    case Read::closed:
    case Read::interrupted:
      throw SystemError("gyrod at " + path + " closed the connection at once (journalctl -u gyrod says why)",
                        ECONNRESET);
  }
  const std::string cls = first.value("class", "");
  if (cls == "ERROR") throw GyrodError("gyrod refused the connection: " + first.value("message", "(no message)"));
  if (cls != "VERSION" || !first.contains("proto_major") || !first.at("proto_major").is_number_integer()) {
    throw GyrodError(path + " is not gyrod's socket: its first record is not a VERSION (" + first.dump() + ")");
  }
  const auto major = first.at("proto_major").get<std::int64_t>();
  if (major != daemon::kProtoMajor) {
    throw GyrodError("gyrod at " + path + " speaks protocol " + std::to_string(major) + "." +
                     std::to_string(first.value("proto_minor", 0)) + "; this gyroctl knows protocol " +
                     std::to_string(daemon::kProtoMajor) + ".x only: use the gyroctl that came with gyrod " +
                     first.value("release", "?"));
  }
  version_ = std::move(first);
}

std::string GyrodClient::next_tag() {
  return "gyroctl-" + std::to_string(++tags_);
}

void GyrodClient::send(const nlohmann::json& request) {
  const std::string line = request.dump() + "\n";
  std::size_t sent = 0;
  while (sent < line.size()) {
    const ssize_t n = ::send(fd_.get(), line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw SystemError("gyrod at " + path_ + " went away (" + std::strerror(errno) + ")", errno);
    }
    sent += static_cast<std::size_t>(n);
  }
}

GyrodClient::Read GyrodClient::read(nlohmann::json& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      const std::string_view line(buffer_.data(), newline);
      out = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      buffer_.erase(0, newline + 1);
      if (out.is_discarded() || !out.is_object()) throw GyrodError("gyrod sent a line that is not a JSON object");
      return Read::record;
    }
    if (eof_) return Read::closed;
    if (buffer_.size() > kMaxLineBytes) throw GyrodError("gyrod sent a line longer than 16 MiB");
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return Read::timeout;
    pollfd fds[2] = {{fd_.get(), POLLIN, 0}, {interrupt_fd_, POLLIN, 0}};
    const int ready = ::poll(fds, interrupt_fd_ >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) throw SystemError(std::string("poll: ") + std::strerror(errno), errno);
    if (ready <= 0) continue;
    if (interrupt_fd_ >= 0 && (fds[1].revents & POLLIN) != 0) return Read::interrupted;
    if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    char chunk[65536];
    const ssize_t n = ::recv(fd_.get(), chunk, sizeof chunk, 0);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      eof_ = true;  // ECONNRESET: gyrod is gone
      continue;
    }
    if (n == 0) {
      eof_ = true;
      continue;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

nlohmann::json GyrodClient::request(nlohmann::json request, std::string_view reply_class,
                                    std::chrono::milliseconds timeout,
                                    const std::function<void(const nlohmann::json&)>& other) {
  const std::string tag = next_tag();
  request["tag"] = tag;
  const std::string cls = request.value("class", "");
  send(request);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    nlohmann::json record;
    switch (read(record, std::max(left, std::chrono::milliseconds(0)))) {
      case Read::record:
        break;
      case Read::timeout:
        throw SystemError("gyrod did not answer " + cls + " within " + std::to_string(timeout.count() / 1000) +
                              " s (systemctl status gyrod)",
                          ETIMEDOUT);
      case Read::closed:
        throw SystemError("gyrod at " + path_ + " went away before it answered " + cls +
                              " (it stopped or restarted: systemctl status gyrod)",
                          ECONNRESET);
      case Read::interrupted:
        throw SystemError("interrupted while waiting for gyrod's answer to " + cls, EINTR);
    }
    const bool ours = record.contains("tag") && record.at("tag") == tag;
    const std::string record_class = record.value("class", "");
    if (ours && record_class == "ERROR") throw GyrodError(record.value("message", "gyrod refused " + cls));
    if (ours && record_class == reply_class) return record;
    // gyrod 0.1.0 sent STATUS and VERSION replies without the tag; nothing else sends them.
    if (!record.contains("tag") && record_class == reply_class && (cls == "STATUS" || cls == "VERSION")) return record;
    if (other) other(record);
  }
}

}  // namespace gyrod::tools::gyroctl

#include "tests/daemon/test_client.hpp"

#include <cerrno>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>

namespace gyrod::daemon::testing {

TestClient::TestClient(const std::string& path, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  for (;;) {
    fd_ = capture::UniqueFd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (::connect(fd_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) return;
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("cannot connect to " + path + ": " + std::strerror(errno));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void TestClient::send_raw(const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_.get(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error(std::string("send: ") + std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
}

void TestClient::send_line(const std::string& line) {
  send_raw(line + "\n");
}

std::optional<std::string> TestClient::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      return line;
    }
    if (eof_) return std::nullopt;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::recv(fd_.get(), chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
    } else {
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
}

std::optional<nlohmann::json> TestClient::read(std::chrono::milliseconds timeout) {
  const auto line = read_line(timeout);
  if (!line) return std::nullopt;
  return nlohmann::json::parse(*line);
}

std::optional<nlohmann::json> TestClient::read_until(const std::string& cls, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    auto record = read(left);
    if (!record) return std::nullopt;
    if (record->value("class", "") == cls) return record;
  }
}

nlohmann::json TestClient::request(const std::string& line, const std::string& cls, std::chrono::milliseconds timeout) {
  send_line(line);
  auto reply = read_until(cls, timeout);
  if (!reply) {
    ADD_FAILURE() << "no " << cls << " reply to " << line;
    return nlohmann::json::object();
  }
  return *reply;
}

int TestClient::pump(const std::function<void(const std::string&)>& on_line) {
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::recv(fd_.get(), chunk, sizeof chunk, MSG_DONTWAIT);
    if (n == 0) eof_ = true;
    if (n <= 0) break;
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
  int lines = 0;
  std::size_t begin = 0;
  for (auto newline = buffer_.find('\n'); newline != std::string::npos; newline = buffer_.find('\n', begin)) {
    on_line(buffer_.substr(begin, newline - begin));
    begin = newline + 1;
    ++lines;
  }
  buffer_.erase(0, begin);  // once, not per line
  return lines;
}

}  // namespace gyrod::daemon::testing

#pragma once
// gyroctl's connection to gyrod's Unix socket (docs/protocol.md): NDJSON both ways, a
// VERSION record first (a protocol major this gyroctl does not know is refused), then
// requests with a tag and the replies that carry it. Errors say what to do: a missing
// socket asks whether gyrod runs, a permission problem names the group to join.

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "capture/unique_fd.hpp"

namespace gyrod::tools::gyroctl {

/// gyrod answered a request with an ERROR record (its `message` is what()), or sent
/// something this gyroctl cannot use (an unknown protocol major, a line that is not JSON).
class GyrodError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kDefaultSocket = "/run/gyrod/gyrod.sock";
inline constexpr const char* kSocketEnvironment = "GYROD_SOCKET";

/// The socket to use: `option` (--socket) if given, else $GYROD_SOCKET, else the default.
[[nodiscard]] std::string resolve_socket_path(const std::string& option);

/// What a connect() failure means for the user, with the fix (errno `error`).
[[nodiscard]] std::string explain_connect_error(const std::string& path, int error);

class GyrodClient {
 public:
  enum class Read { record, timeout, closed, interrupted };

  /// Connects, reads VERSION and checks proto_major. Throws SystemError (what() is the
  /// whole message, with the fix), InputError (an impossible path) or GyrodError.
  explicit GyrodClient(const std::string& path, std::chrono::milliseconds timeout = std::chrono::seconds(5));

  [[nodiscard]] const nlohmann::json& version() const { return version_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// reads return `interrupted` when this fd becomes readable (a signalfd); -1: none.
  void set_interrupt_fd(int fd) { interrupt_fd_ = fd; }

  void send(const nlohmann::json& request);
  /// The next record (any class). `closed`: gyrod closed the connection.
  Read read(nlohmann::json& out, std::chrono::milliseconds timeout);

  /// Sends `request` with a fresh tag and returns the reply of class `reply_class` that
  /// carries it; every other record goes to `other` (if given). Throws GyrodError for an
  /// ERROR with the tag; SystemError if gyrod does not answer within `timeout`, closes the
  /// connection, or an interrupt comes.
  nlohmann::json request(nlohmann::json request, std::string_view reply_class,
                         std::chrono::milliseconds timeout = std::chrono::seconds(10),
                         const std::function<void(const nlohmann::json&)>& other = {});

  /// A tag not used before on this connection.
  [[nodiscard]] std::string next_tag();

 private:
  std::string path_;
  capture::UniqueFd fd_;
  std::string buffer_;
  bool eof_ = false;
  int interrupt_fd_ = -1;
  int tags_ = 0;
  nlohmann::json version_;
};

}  // namespace gyrod::tools::gyroctl

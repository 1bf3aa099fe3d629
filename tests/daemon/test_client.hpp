#pragma once
// A blocking NDJSON client of gyrod's socket for tests: connect, send a line, read
// records with a timeout.

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "capture/unique_fd.hpp"

namespace gyrod::daemon::testing {

class TestClient {
 public:
  /// Connects to `path`, retrying until `timeout` (the server may still be starting;
  /// a sanitised gyrod on a loaded machine takes many seconds to load its libraries).
  /// Defaults are generous: they bound a hang, they never time the code under test.
  explicit TestClient(const std::string& path, std::chrono::milliseconds timeout = std::chrono::milliseconds(60000));

  void send_line(const std::string& line);
  void send_raw(const std::string& bytes);
  /// The next line, or nullopt on timeout or EOF (eof() tells which).
  std::optional<std::string> read_line(std::chrono::milliseconds timeout = std::chrono::milliseconds(30000));
  /// The next record, parsed (fails the test on invalid JSON).
  std::optional<nlohmann::json> read(std::chrono::milliseconds timeout = std::chrono::milliseconds(30000));
  /// Reads until a record of `cls` arrives; nullopt on timeout or EOF.
  std::optional<nlohmann::json> read_until(const std::string& cls,
                                           std::chrono::milliseconds timeout = std::chrono::milliseconds(30000));
  /// Sends `line` and reads until the reply of class `cls`; on timeout or EOF fails the
  /// test (naming the request) and returns an empty object.
  nlohmann::json request(const std::string& line, const std::string& cls,
                         std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));
  [[nodiscard]] bool eof() const { return eof_; }
  [[nodiscard]] int fd() const { return fd_.get(); }
  /// Reads what is available without waiting; returns complete lines consumed.
  int pump(const std::function<void(const std::string&)>& on_line);

 private:
  capture::UniqueFd fd_;
  std::string buffer_;
  bool eof_ = false;
};

}  // namespace gyrod::daemon::testing

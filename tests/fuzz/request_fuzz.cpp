// The socket's request parser: any line is a request or an ERROR whose message stays
// short, whatever the line holds (depth, size, NUL bytes, invalid UTF-8).
#include <string_view>

#include "daemon/request.hpp"
#include "tests/fuzz/fuzz_target.hpp"

GYROD_FUZZ_TARGET(request) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const auto parsed = gyrod::daemon::parse_request(line);
  if (const auto* error = std::get_if<gyrod::daemon::RequestError>(&parsed)) {
    gyrod::fuzz::require(!error->message.empty(), "an ERROR without a message");
    gyrod::fuzz::require(error->message.size() < 600, "an ERROR that grows with the request");
    gyrod::fuzz::require(error->tag.size() <= gyrod::daemon::kMaxTagBytes, "a tag longer than the limit");
  }
  return 0;
}

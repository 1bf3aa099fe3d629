#include "daemon/output_buffer.hpp"

#include <cstring>

namespace gyrod::daemon {

OutputBuffer::OutputBuffer(std::size_t capacity)
    : data_(std::make_unique_for_overwrite<char[]>(capacity)), capacity_(capacity) {}

bool OutputBuffer::append(std::string_view bytes) {
  if (bytes.size() > free()) return false;
  if (end_ + bytes.size() > capacity_) {
    // Move the pending bytes to the front; happens at most once per buffer's worth of output.
    std::memmove(data_.get(), data_.get() + begin_, size());
    end_ -= begin_;
    begin_ = 0;
  }
  std::memcpy(data_.get() + end_, bytes.data(), bytes.size());
  end_ += bytes.size();
  return true;
}

void OutputBuffer::consume(std::size_t n) {
  begin_ += n < size() ? n : size();
  if (begin_ == end_) begin_ = end_ = 0;
}

}  // namespace gyrod::daemon

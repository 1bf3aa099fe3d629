#pragma once
// A client's bounded output queue: whole records go in or nothing does, so a slow
// client never gets half a line, and its memory is capped. The storage is allocated
// once at connect and never touched beyond what is used (untouched pages cost no RAM).

#include <cstddef>
#include <memory>
#include <string_view>

namespace gyrod::daemon {

class OutputBuffer {
 public:
  explicit OutputBuffer(std::size_t capacity);

  /// Appends all of `bytes`, or nothing if they do not fit; true if appended.
  bool append(std::string_view bytes);
  [[nodiscard]] std::string_view pending() const { return {data_.get() + begin_, end_ - begin_}; }
  void consume(std::size_t n);

  [[nodiscard]] bool empty() const { return begin_ == end_; }
  [[nodiscard]] std::size_t size() const { return end_ - begin_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] std::size_t free() const { return capacity_ - size(); }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t capacity_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

}  // namespace gyrod::daemon

#pragma once
// The mmap'd buffers of one VIDIOC_REQBUFS allocation, unmapped through the seam when
// destroyed. They may outlive their device fd: after an unplug the processing thread
// can still hold frames in them, so the capture keeps the set until all come back.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "capture/device_io.hpp"

namespace gyrod::capture {

class MappedBuffers {
 public:
  MappedBuffers(DeviceIo& io, std::uint64_t generation) : io_(io), generation_(generation) {}
  MappedBuffers(const MappedBuffers&) = delete;
  MappedBuffers& operator=(const MappedBuffers&) = delete;
  ~MappedBuffers();

  void add(void* address, std::size_t length);

  [[nodiscard]] std::size_t size() const { return maps_.size(); }
  [[nodiscard]] std::uint8_t* data(std::uint32_t index) const {
    return static_cast<std::uint8_t*>(maps_[index].address);
  }
  [[nodiscard]] std::size_t length(std::uint32_t index) const { return maps_[index].length; }
  [[nodiscard]] std::uint64_t generation() const { return generation_; }

  // Bookkeeping of the capture thread: which buffers the processing side holds.
  void lend(std::uint32_t index);
  void give_back(std::uint32_t index);
  [[nodiscard]] bool lent(std::uint32_t index) const { return lent_[index]; }
  [[nodiscard]] int outstanding() const { return outstanding_; }

 private:
  struct Map {
    void* address;
    std::size_t length;
  };
  DeviceIo& io_;
  std::uint64_t generation_;
  std::vector<Map> maps_;
  std::vector<bool> lent_;
  int outstanding_ = 0;
};

}  // namespace gyrod::capture

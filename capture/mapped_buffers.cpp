#include "capture/mapped_buffers.hpp"

namespace gyrod::capture {

MappedBuffers::~MappedBuffers() {
  for (const auto& m : maps_) io_.munmap(m.address, m.length);
}

void MappedBuffers::add(void* address, std::size_t length) {
  maps_.push_back({address, length});
  lent_.push_back(false);
}

void MappedBuffers::lend(std::uint32_t index) {
  if (!lent_[index]) {
    lent_[index] = true;
    ++outstanding_;
  }
}

void MappedBuffers::give_back(std::uint32_t index) {
  if (index < lent_.size() && lent_[index]) {
    lent_[index] = false;
    --outstanding_;
  }
}

}  // namespace gyrod::capture

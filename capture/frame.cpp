#include "capture/frame.hpp"

#include <utility>

#include "capture/buffer_lease.hpp"

namespace gyrod::capture {

Frame& Frame::operator=(Frame&& other) noexcept {
  if (this != &other) {
    release();
    lease_ = std::move(other.lease_);
    generation_ = other.generation_;
    index_ = other.index_;
    slot_ = std::exchange(other.slot_, -1);
    grey_ = std::move(other.grey_);
    decoded_rows_ = other.decoded_rows_;
    raw_ = other.raw_;
    lost_ = other.lost_;
  }
  return *this;
}

void Frame::release() {
  if (!lease_) return;
  grey_.release();  // a view into the lease's mappings (GREY) or a decode slot
  decoded_rows_.clear();
  raw_.bytes = {};
  lease_->give_back(generation_, index_, slot_);
  slot_ = -1;
  lease_.reset();  // the last holder, once the Capture is gone, unmaps the buffers
}

}  // namespace gyrod::capture

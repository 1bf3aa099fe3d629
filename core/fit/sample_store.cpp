#include "core/fit/sample_store.hpp"

namespace gyrod::core::fit {

SampleStore::SampleStore(std::int64_t reserve_samples) {
  const auto chunks = static_cast<std::size_t>((reserve_samples + kChunkSamples - 1) / kChunkSamples);
  chunks_.reserve(chunks + 64);
  for (std::size_t c = 0; c < chunks; ++c) chunks_.push_back(std::make_unique_for_overwrite<Chunk>());
}

void SampleStore::push(double t_s, double u_incr, float sigma_incr) {
  const std::size_t c = index(size_);
  if (c == chunks_.size()) chunks_.push_back(std::make_unique_for_overwrite<Chunk>());  // beyond the reserve
  Chunk& k = *chunks_[c];
  const std::size_t o = offset(size_);
  k.t[o] = t_s;
  k.u[o] = u_incr;
  k.sigma[o] = sigma_incr;
  k.flag[o] = SampleFlag::used;
  ++size_;
}

std::int64_t SampleStore::bytes_allocated() const {
  return static_cast<std::int64_t>(chunks_.size() * sizeof(Chunk) + chunks_.capacity() * sizeof(chunks_[0]));
}

}  // namespace gyrod::core::fit

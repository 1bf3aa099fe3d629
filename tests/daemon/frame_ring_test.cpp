// FrameRing (daemon/frame_ring.hpp): what goes in comes out, byte for byte and in order;
// a frame that does not fit is refused whole; an entry never straddles the ring's end.
#include "daemon/frame_ring.hpp"

#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

namespace gyrod::daemon {
namespace {

using capture::RawBuffer;

// Pseudo-random payload bytes that depend on the frame's sequence number (xorshift64).
void fill_payload(std::vector<std::uint8_t>& bytes, std::int64_t seq) {
  std::uint64_t x = 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(seq) * 0xBF58476D1CE4E5B9ULL);
  for (auto& b : bytes) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x >> 32);
  }
}

// A frame whose every header field differs from frame to frame.
struct RingFrame {
  std::vector<std::uint8_t> payload;
  RawBuffer raw;

  RingFrame(std::int64_t seq, std::size_t bytes) : payload(bytes) {
    fill_payload(payload, seq);
    const auto s = static_cast<std::uint32_t>(seq);
    raw.format.pixel_format = seq % 2 == 0 ? capture::PixelFormat::grey : capture::PixelFormat::mjpeg;
    raw.format.fourcc = 0x10000000U + s;
    raw.format.width_px = 640 + s;
    raw.format.height_px = 480 + 2 * s;
    raw.format.bytes_per_line = 3 * s + 1;
    raw.format.size_image = 5 * s + 7;
    raw.bytes = payload;
    raw.flags = 0x2000U ^ (s * 17);
    raw.device_sequence = 1000 + s;
    raw.driver_timestamp_sec = 1'700'000'000 + seq;
    raw.driver_timestamp_usec = (seq * 37) % 1'000'000;
    raw.sequence = seq;
    raw.timestamp_us = 40'000 * seq - 3;
    raw.timestamp_source = static_cast<capture::TimestampSource>(seq % 5);
  }
};

FrameRing::Tag tag_of(std::int64_t seq) {
  return {static_cast<std::uint32_t>(seq % 3 + 1), static_cast<std::uint64_t>(seq) * 11 + 5};
}

// Everything an entry carries equals what was pushed (the format field by field: its
// operator== ignores size_image).
void expect_entry(const FrameRing::Entry& e, const FrameRing::Tag& tag, const RawBuffer& raw) {
  EXPECT_EQ(e.tag.kind, tag.kind);
  EXPECT_EQ(e.tag.job, tag.job);
  EXPECT_EQ(e.raw.format.pixel_format, raw.format.pixel_format);
  EXPECT_EQ(e.raw.format.fourcc, raw.format.fourcc);
  EXPECT_EQ(e.raw.format.width_px, raw.format.width_px);
  EXPECT_EQ(e.raw.format.height_px, raw.format.height_px);
  EXPECT_EQ(e.raw.format.bytes_per_line, raw.format.bytes_per_line);
  EXPECT_EQ(e.raw.format.size_image, raw.format.size_image);
  EXPECT_EQ(e.raw.flags, raw.flags);
  EXPECT_EQ(e.raw.device_sequence, raw.device_sequence);
  EXPECT_EQ(e.raw.driver_timestamp_sec, raw.driver_timestamp_sec);
  EXPECT_EQ(e.raw.driver_timestamp_usec, raw.driver_timestamp_usec);
  EXPECT_EQ(e.raw.sequence, raw.sequence);
  EXPECT_EQ(e.raw.timestamp_us, raw.timestamp_us);
  EXPECT_EQ(e.raw.timestamp_source, raw.timestamp_source);
  ASSERT_EQ(e.raw.bytes.size(), raw.bytes.size());
  EXPECT_EQ(raw.bytes.empty() || std::memcmp(e.raw.bytes.data(), raw.bytes.data(), raw.bytes.size()) == 0, true)
      << "payload of frame " << raw.sequence << " differs";
}

// Pops the oldest entry, checking it is frame `seq` of `bytes` bytes.
void pop_expecting(FrameRing& ring, std::int64_t seq, std::size_t bytes) {
  FrameRing::Entry e;
  ASSERT_TRUE(ring.peek(e)) << "frame " << seq << " missing";
  const RingFrame f(seq, bytes);
  expect_entry(e, tag_of(seq), f.raw);
  ring.pop();
}

// Where the ring's memory starts and how long an entry's header is, from where two
// empty entries pushed into a fresh ring land.
struct Layout {
  const std::uint8_t* base = nullptr;
  std::size_t header_bytes = 0;
};
Layout layout_of_fresh(FrameRing& ring) {
  const std::uint8_t unused = 0;
  RawBuffer empty;
  empty.bytes = std::span<const std::uint8_t>(&unused, 0);
  EXPECT_TRUE(ring.try_push({}, empty));
  EXPECT_TRUE(ring.try_push({}, empty));
  FrameRing::Entry a;
  FrameRing::Entry b;
  EXPECT_TRUE(ring.peek(a));
  ring.pop();
  EXPECT_TRUE(ring.peek(b));
  ring.pop();
  const auto header = static_cast<std::size_t>(b.raw.bytes.data() - a.raw.bytes.data());
  return {a.raw.bytes.data() - header, header};
}

TEST(FrameRing, EntriesRoundTripWithTagsAndHeaders) {
  FrameRing ring(64 * 1024);
  EXPECT_TRUE(ring.empty());
  const std::vector<std::size_t> sizes = {0, 1, 7, 8, 9, 1000, 4096, 20000};
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const RingFrame f(static_cast<std::int64_t>(i), sizes[i]);
    ASSERT_TRUE(ring.try_push(tag_of(static_cast<std::int64_t>(i)), f.raw)) << "size " << sizes[i];
    EXPECT_FALSE(ring.empty());
  }
  for (std::size_t i = 0; i < sizes.size(); ++i) pop_expecting(ring, static_cast<std::int64_t>(i), sizes[i]);
  EXPECT_TRUE(ring.empty());
  FrameRing::Entry e;
  EXPECT_FALSE(ring.peek(e));
}

TEST(FrameRing, PeekWithoutPopReturnsTheSameEntry) {
  FrameRing ring(16 * 1024);
  const RingFrame a(1, 100);
  const RingFrame b(2, 200);
  ASSERT_TRUE(ring.try_push(tag_of(1), a.raw));
  ASSERT_TRUE(ring.try_push(tag_of(2), b.raw));
  FrameRing::Entry first;
  FrameRing::Entry again;
  ASSERT_TRUE(ring.peek(first));
  ASSERT_TRUE(ring.peek(again));
  EXPECT_EQ(first.raw.bytes.data(), again.raw.bytes.data());
  expect_entry(again, tag_of(1), a.raw);
  ring.pop();
  pop_expecting(ring, 2, 200);
}

TEST(FrameRing, FifoUntilFullThenRefusesWithoutWriting) {
  FrameRing ring(16 * 1024);
  constexpr std::size_t kBytes = 3000;
  std::int64_t pushed = 0;
  while (true) {
    const RingFrame f(pushed, kBytes);
    if (!ring.try_push(tag_of(pushed), f.raw)) break;
    ++pushed;
    ASSERT_LT(pushed, 100) << "a 16 KiB ring never filled";
  }
  ASSERT_GE(pushed, 2);
  EXPECT_LE(static_cast<std::size_t>(pushed) * kBytes, ring.capacity_bytes());
  // Refused again and again: nothing of those frames may appear or damage the others.
  for (std::int64_t k = 0; k < 5; ++k) {
    const RingFrame f(1000 + k, kBytes);
    EXPECT_FALSE(ring.try_push(tag_of(1000 + k), f.raw));
  }
  // Room for one more after one pop, and the order holds across it.
  pop_expecting(ring, 0, kBytes);
  {
    const RingFrame f(pushed, kBytes);
    EXPECT_TRUE(ring.try_push(tag_of(pushed), f.raw));
    ++pushed;
  }
  for (std::int64_t seq = 1; seq < pushed; ++seq) pop_expecting(ring, seq, kBytes);
  EXPECT_TRUE(ring.empty());
}

TEST(FrameRing, RefusesAPayloadLargerThanMaxEvenWhenEmpty) {
  FrameRing ring(16 * 1024);
  const std::size_t max = ring.max_payload_bytes();
  ASSERT_GT(max, 0u);
  EXPECT_LE(max, ring.capacity_bytes() / 2);
  const RingFrame too_big(1, max + 1);
  EXPECT_FALSE(ring.try_push(tag_of(1), too_big.raw));
  EXPECT_TRUE(ring.empty());
  const RingFrame much_too_big(2, 2 * ring.capacity_bytes());
  EXPECT_FALSE(ring.try_push(tag_of(2), much_too_big.raw));
  EXPECT_TRUE(ring.empty());
  // Two of the largest always fit.
  const RingFrame a(3, max);
  const RingFrame b(4, max);
  EXPECT_TRUE(ring.try_push(tag_of(3), a.raw));
  EXPECT_TRUE(ring.try_push(tag_of(4), b.raw));
  pop_expecting(ring, 3, max);
  pop_expecting(ring, 4, max);
}

TEST(FrameRing, CapacityIsRoundedUpToPages) {
  FrameRing ring(1);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  EXPECT_EQ(ring.capacity_bytes() % page, 0u);
  EXPECT_GE(ring.capacity_bytes(), page);
  const RingFrame f(1, ring.max_payload_bytes());
  EXPECT_TRUE(ring.try_push(tag_of(1), f.raw));
  pop_expecting(ring, 1, ring.max_payload_bytes());
}

// At every ring position an empty ring takes the largest payload: a wrap marker
// never costs an entry that fits.
TEST(FrameRing, AnEmptyRingTakesTheLargestPayloadAtEveryPosition) {
  FrameRing ring(16 * 1024);
  const std::size_t max = ring.max_payload_bytes();
  for (std::int64_t step = 0; step < 64; ++step) {
    const RingFrame small(step, static_cast<std::size_t>(step) * 61 % 997);
    ASSERT_TRUE(ring.try_push(tag_of(step), small.raw));
    pop_expecting(ring, step, small.payload.size());
    const RingFrame big(1000 + step, max);
    ASSERT_TRUE(ring.try_push(tag_of(1000 + step), big.raw)) << "step " << step;
    pop_expecting(ring, 1000 + step, max);
  }
}

// Entries that would cross the end start over at the beginning; a payload is never
// split and always lies inside the ring, at several sizes (including one whose entries
// end exactly at the ring's end, and a full ring while wrapping).
TEST(FrameRing, AnEntryThatWouldCrossTheEndStartsOverAtTheBeginning) {
  constexpr std::size_t kCapacity = 16 * 1024;
  std::size_t header = 0;
  {
    FrameRing probe(kCapacity);
    header = layout_of_fresh(probe).header_bytes;
    ASSERT_GT(header, 0u);
    ASSERT_EQ(header % 8, 0u);
  }
  const std::size_t exact = kCapacity / 4 - header;  // four entries fill the ring exactly
  const std::vector<std::size_t> sizes = {1, 7, 8, 13, 100, 1000, 1500, 3000, exact, exact + 1, 5000, 8000};
  for (const std::size_t size : sizes) {
    SCOPED_TRACE("payload " + std::to_string(size));
    FrameRing ring(kCapacity);
    ASSERT_EQ(ring.capacity_bytes(), kCapacity);
    if (size > ring.max_payload_bytes()) continue;
    const Layout layout = layout_of_fresh(ring);
    const std::uint8_t* const begin = layout.base;
    const std::uint8_t* const end = layout.base + kCapacity;
    std::int64_t next_push = 0;
    std::int64_t next_pop = 0;
    int wraps = 0;
    int refusals = 0;
    const std::uint8_t* last = nullptr;
    // Keep the ring as full as it goes, popping one entry whenever it refuses.
    while (next_pop < static_cast<std::int64_t>(4 * kCapacity / (size + header)) + 8) {
      const RingFrame f(next_push, size);
      if (ring.try_push(tag_of(next_push), f.raw)) {
        ++next_push;
        continue;
      }
      ++refusals;
      FrameRing::Entry e;
      ASSERT_TRUE(ring.peek(e)) << "refused while empty";
      const std::uint8_t* at = e.raw.bytes.data();
      EXPECT_GE(at, begin + header);
      EXPECT_LE(at + size, end) << "a payload crosses the ring's end";
      if (last != nullptr && at < last) {
        ++wraps;
        EXPECT_EQ(at, begin + header) << "after a wrap the entry starts at the ring's beginning";
      }
      last = at;
      const RingFrame want(next_pop, size);
      expect_entry(e, tag_of(next_pop), want.raw);
      ring.pop();
      ++next_pop;
    }
    EXPECT_GE(wraps, 2);
    EXPECT_GT(refusals, 0);
    while (next_pop < next_push) pop_expecting(ring, next_pop++, size);
    EXPECT_TRUE(ring.empty());
  }
}

TEST(FrameRing, DiscardWhenEmptyKeepsTheRingUsable) {
  FrameRing ring(16 * 1024);
  std::int64_t seq = 0;
  for (int round = 0; round < 6; ++round) {
    // Leave head and tail somewhere else each round, then discard an empty ring.
    for (int k = 0; k <= round; ++k) {
      const RingFrame f(seq, 2500 + 300 * static_cast<std::size_t>(round));
      ASSERT_TRUE(ring.try_push(tag_of(seq), f.raw));
      pop_expecting(ring, seq, f.payload.size());
      ++seq;
    }
    ASSERT_TRUE(ring.empty());
    ring.discard();
    EXPECT_TRUE(ring.empty());
    FrameRing::Entry e;
    EXPECT_FALSE(ring.peek(e));
    const std::int64_t first = seq;
    while (true) {
      const RingFrame f(seq, 1777);
      if (!ring.try_push(tag_of(seq), f.raw)) break;
      ++seq;
    }
    EXPECT_GE(seq - first, 4);
    for (std::int64_t s = first; s < seq; ++s) pop_expecting(ring, s, 1777);
    EXPECT_TRUE(ring.empty());
  }
}

// The recorder prefaults the ring before a recording so that the processing thread's
// copies take no page faults (mincore says which pages are resident).
TEST(FrameRing, PrefaultMakesEveryPageResidentAndKeepsTheEntries) {
  FrameRing ring(256 * 1024);
  const Layout layout = layout_of_fresh(ring);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t pages = ring.capacity_bytes() / page;
  const auto resident = [&] {
    std::vector<unsigned char> in_core(pages);
    EXPECT_EQ(::mincore(const_cast<std::uint8_t*>(layout.base), ring.capacity_bytes(), in_core.data()), 0);
    std::size_t n = 0;
    for (const unsigned char c : in_core) n += c & 1U;
    return n;
  };
  ring.discard();
  EXPECT_LT(resident(), pages / 2);
  // Not empty: nothing is written, the entries stay as they were.
  const RingFrame a(1, 5000);
  const RingFrame b(2, 70000);
  ASSERT_TRUE(ring.try_push(tag_of(1), a.raw));
  ASSERT_TRUE(ring.try_push(tag_of(2), b.raw));
  EXPECT_FALSE(ring.prefault());
  pop_expecting(ring, 1, 5000);
  pop_expecting(ring, 2, 70000);
  // Empty: every page resident, and the ring as usable as before.
  ring.discard();
  EXPECT_LT(resident(), pages / 2);
  EXPECT_TRUE(ring.prefault());
  EXPECT_EQ(resident(), pages);
  for (std::int64_t seq = 3; seq < 9; ++seq) {
    const RingFrame f(seq, 30000);
    ASSERT_TRUE(ring.try_push(tag_of(seq), f.raw));
  }
  for (std::int64_t seq = 3; seq < 9; ++seq) pop_expecting(ring, seq, 30000);
  EXPECT_TRUE(ring.empty());
}

// One producer, one consumer, as the recorder uses the ring. The producer drops what
// does not fit (as the recorder does); the consumer must see every accepted frame once,
// in order, byte for byte.
TEST(FrameRing, TwoThreadsEveryAcceptedFrameArrivesIntact) {
  FrameRing ring(128 * 1024);
  constexpr std::int64_t kFrames = 6000;
  const std::size_t max = ring.max_payload_bytes();
  // Sizes from 0 to the largest, most of them small; a few times the largest.
  const auto size_of = [max](std::int64_t seq) -> std::size_t {
    if (seq % 97 == 0) return max;
    const auto r = static_cast<std::size_t>((static_cast<std::uint64_t>(seq) * 2654435761U) >> 7);
    return seq % 5 == 0 ? r % (max + 1) : r % 4096;
  };
  std::atomic<bool> done{false};
  std::int64_t refused = 0;
  std::thread producer([&] {
    for (std::int64_t seq = 0; seq < kFrames; ++seq) {
      RingFrame f(seq, size_of(seq));
      if (!ring.try_push(tag_of(seq), f.raw)) {
        ++refused;
        std::this_thread::yield();
      }
    }
    done.store(true);
  });
  std::int64_t received = 0;
  std::int64_t last_seq = -1;
  std::int64_t failures = 0;
  std::vector<std::uint8_t> want;
  for (;;) {
    FrameRing::Entry e;
    if (!ring.peek(e)) {
      if (done.load() && ring.empty()) break;
      std::this_thread::yield();
      continue;
    }
    const std::int64_t seq = e.raw.sequence;
    want.resize(size_of(seq));
    fill_payload(want, seq);
    const FrameRing::Tag tag = tag_of(seq);
    const bool ok = seq > last_seq && seq < kFrames && e.tag.kind == tag.kind && e.tag.job == tag.job &&
                    e.raw.timestamp_us == 40'000 * seq - 3 && e.raw.device_sequence == 1000 + seq &&
                    e.raw.bytes.size() == want.size() &&
                    (want.empty() || std::memcmp(e.raw.bytes.data(), want.data(), want.size()) == 0);
    if (!ok && failures++ < 5) ADD_FAILURE() << "frame " << seq << " after " << last_seq << " arrived damaged";
    last_seq = seq;
    ++received;
    ring.pop();
  }
  producer.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(received + refused, kFrames);
  EXPECT_GT(received, 0);
  EXPECT_TRUE(ring.empty());
}

}  // namespace
}  // namespace gyrod::daemon

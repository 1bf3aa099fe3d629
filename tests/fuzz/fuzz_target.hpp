#pragma once
// One fuzz harness, two ways to run it. Built with -DGYROD_LIBFUZZER (scripts/run-fuzz:
// clang, -fsanitize=fuzzer,address,undefined) the harness is libFuzzer's
// LLVMFuzzerTestOneInput, one executable per target. Built normally (the test suite),
// every harness is registered by name and fuzz_seed_replay runs the seed corpus
// (tests/fuzz/corpus/<name>/) through each, so the harnesses cannot rot.
//
// A harness returns 0; it aborts (a crash the fuzzer reports) when an invariant of
// the code under test breaks: anything but the documented exception escapes, or an
// answer is not what the code promises (an ERROR that grows with its input, a config
// the loader accepted that the readout refuses, an image beyond the size cap).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace gyrod::fuzz {

using Target = int (*)(const std::uint8_t* data, std::size_t size);

/// Registers `target` under `name` (replay builds only).
struct Registration {
  Registration(const char* name, Target target);
};

/// Aborts with `what` when `ok` is false: the fuzzer's crash report then says which invariant broke.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace gyrod::fuzz

#if defined(GYROD_LIBFUZZER)
#define GYROD_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#else
#define GYROD_FUZZ_TARGET(name)                                                                       \
  static int gyrod_fuzz_##name(const std::uint8_t* data, std::size_t size);                           \
  static const ::gyrod::fuzz::Registration gyrod_fuzz_registration_##name(#name, &gyrod_fuzz_##name); \
  static int gyrod_fuzz_##name(const std::uint8_t* data, std::size_t size)
#endif

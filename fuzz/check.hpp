#pragma once
// What every harness shares: FUZZ_CHECK, the property check that aborts (libFuzzer then saves
// the input as a crash), and the harness entry point's declaration.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

/// Aborts with `what` (and where) unless `condition` holds.
#define FUZZ_CHECK(condition, what)                                                            \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: property failed: %s: %s\n", __FILE__, __LINE__, #condition, \
                   what);                                                                      \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

// libFuzzer entry point of the sweep target (fuzz/fuzz_targets.h).
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  openkrash::fuzz::FuzzSweep(data, size, OPENKRASH_SOURCE_DIR "/cases/sweeps");
  return 0;
}

// libFuzzer entry point of the model target (fuzz/fuzz_targets.h).
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  openkrash::fuzz::FuzzModel(data, size);
  return 0;
}

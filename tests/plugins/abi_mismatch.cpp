// A test plugin built with a different ABI number: the loader must refuse it, naming both versions.
#include "fish/backend.h"

namespace {
const fish_backend_api api = {
    FISH_BACKEND_ABI_VERSION + 1,  // deliberately wrong
    sizeof(fish_backend_api),
    "abi_mismatch", "0.0.0", "test plugin with a mismatched ABI version", "{}",
    nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const fish_backend_api* fish_backend_entry(void) {
  return &api;
}

// What the simple test backends (probe, nan) share: no fields, an error string in
// fish_backend::error, and the table built from their create/solve/accept. They keep history
// (probe its last positions, nan its step count) that they do not checkpoint: save writes a marker
// so that a run can checkpoint, and load refuses, so that a resumed run cannot go on wrongly.
#pragma once

#include <cstdio>
#include <string>

#include "fish/backend.h"
#include "plugin_api.hpp"

namespace fish::test_plugin {

template <class Self>
int no_fields(Self*, const char*, int64_t) { return FISH_OK; }
template <class Self>
int no_checkpoint(Self* self, const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (!f || std::fputs("test backend: not resumable\n", f) < 0 || std::fclose(f) != 0)
    return self->error = std::string("cannot write ") + path, FISH_ERROR;
  return FISH_OK;
}
template <class Self>
int no_resume(Self* self, const char*) {
  self->error = "this test backend cannot resume a run (it does not checkpoint its history)";
  return FISH_ERROR;
}

// The API table of a stateless test backend.
constexpr fish_backend_api table(const char* name, const char* description, const char* schema,
                                 decltype(fish_backend_api::create) create, decltype(fish_backend_api::solve) solve,
                                 decltype(fish_backend_api::accept) accept) {
  return {FISH_BACKEND_ABI_VERSION, sizeof(fish_backend_api), name, "1.0.0", description, schema, create, solve, accept,
          no_fields<fish_backend>, no_checkpoint<fish_backend>, no_resume<fish_backend>, nullptr, nullptr,
          fish::plugin::last_error<fish_backend>, fish::plugin::destroy<fish_backend>, nullptr, nullptr, nullptr};
}

}  // namespace fish::test_plugin

// What the stateless test backends (probe, nan) share: no fields, nothing to checkpoint, an error
// string in fish_backend::error, and the table built from their create/solve/accept.
#pragma once

#include "fish/backend.h"

namespace fish::test_plugin {

template <class Self>
int no_fields(Self*, const char*, int64_t) { return FISH_OK; }
template <class Self>
int no_checkpoint(Self*, const char*) { return FISH_OK; }
template <class Self>
const char* last_error(const Self* self) { return self->error.c_str(); }
template <class Self>
void destroy(Self* self) { delete self; }

// The API table of a stateless test backend.
constexpr fish_backend_api table(const char* name, const char* description, const char* schema,
                                 decltype(fish_backend_api::create) create, decltype(fish_backend_api::solve) solve,
                                 decltype(fish_backend_api::accept) accept) {
  return {FISH_BACKEND_ABI_VERSION, sizeof(fish_backend_api), name, "1.0.0", description, schema, create, solve, accept,
          no_fields<fish_backend>, no_checkpoint<fish_backend>, no_checkpoint<fish_backend>, nullptr, nullptr,
          last_error<fish_backend>, destroy<fish_backend>};
}

}  // namespace fish::test_plugin

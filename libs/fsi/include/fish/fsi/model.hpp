// The model a backend is created with, from a case: bodies with their parents, mass properties
// (as given, or from the shapes) and surface meshes in their body frames.
#pragma once

#include <optional>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"

namespace fish::fsi {

backend::ModelDescription model_description(const cases::Case& c);

// Creates the case's backend in `into`. A backend that refuses its section or the model (its
// create fails) is the case's input error, marked at backends.NAME: fishrun --check and a run
// report it alike.
void create_backend(std::optional<backend::Instance>& into, const cases::Case& c, const backend::Plugin& plugin,
                    const backend::ModelDescription& description);

}  // namespace fish::fsi

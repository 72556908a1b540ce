// The multibody model of a case (libs/case): bodies, joints, laws, reference DOFs, gravity.
#pragma once

#include "fish/case/case.hpp"
#include "fish/mbd/model.hpp"

namespace fish::mbd {

// The time function as a motion law (value, rate, acceleration).
MotionLaw motion_law(const cases::TimeFunction& f);

ModelSpec model_spec(const cases::Case& c);
// build_model(model_spec(c)); the case loader has already checked what build_model checks.
Model build_model(const cases::Case& c);

}  // namespace fish::mbd

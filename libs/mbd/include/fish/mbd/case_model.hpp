// The multibody model of a case (libs/case): bodies, joints, laws, reference DOFs, gravity.
#pragma once

#include "fish/case/case.hpp"
#include "fish/mbd/model.hpp"

namespace fish::mbd {

// The time function as a motion law (value, rate, acceleration).
MotionLaw motion_law(const cases::TimeFunction& f);

// A midline hinge (eqs. 4.5-4.6) as a motion law.
MotionLaw midline_law(const cases::MidlineDrive& drive);

ModelSpec model_spec(const cases::Case& c);
// build_model(model_spec(c)); the case loader has already checked what build_model checks.
Model build_model(const cases::Case& c);

}  // namespace fish::mbd

// Every public header of the core target compiles under the core's flags
// (-fno-exceptions -fno-rtti, warnings as errors), header-only ones included.
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/decision_rule.hpp"
#include "tissueq/learning/features.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/schedules.hpp"
#include "tissueq/learning/toy_plant.hpp"
#include "tissueq/learning/types.hpp"

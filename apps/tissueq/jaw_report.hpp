#pragma once
// summary.json `jaws` of `tissueq run` (docs/run.md): per jaw axis of the CAN
// arm (rcm, jaw: true) its grasper, node, phase, last position, whether the
// close was reached and in how many SYNCs, and whether it was opened or why
// it was left closed. Not real-time (builds JSON); called after the shutdown.
#include <nlohmann/json.hpp>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::cli {

// An array with one object per jaw axis (empty without jaws). `fail_safe`:
// the run ended by a safe stop (then a jaw is never opened).
nlohmann::json jaws_json(const hal_can::CanMaster& m, bool fail_safe);

}  // namespace tissueq::cli

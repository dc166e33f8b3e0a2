#pragma once
// The closed loop's tuning overrides (system::SessionTuning) as command-line
// options, so that each row of docs/reproduction.md is one command.
#include <CLI/CLI.hpp>

#include "tissueq/system/scene_setup.hpp"

namespace tissueq::cli {

using system::SessionTuning;

// Adds --error-scale, --lr-gain, --lr-k, --nlms, --min-area-fraction,
// --min-fill-ratio, --retreat, --stop-prior, --action-mask, --full-frames and
// --max-stretch-mm to a command.
void add_tuning_options(CLI::App* sub, SessionTuning& t);

}  // namespace tissueq::cli

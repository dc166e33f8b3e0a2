# tissueq::learning — the paper's linear approximate Q-learner, its schedules,
# features, PRNG, the baseline controllers and a toy plant. Core (no exceptions,
# no RTTI), Eigen only: usable without any HAL, bus, camera or thread.
tissueq_library(learning CORE
  SOURCES
    src/broyden_servo.cpp
    src/core_headers.cpp
    src/q_learner.cpp
    src/toy_plant.cpp
  DEPS Eigen3::Eigen tissueq::rt)

# tissueq::learning_io — policy.json reading and writing. Not core: it wraps
# nlohmann-json (which throws) and the file system.
find_package(nlohmann_json REQUIRED)
tissueq_library(learning_io
  SOURCES src/policy_file.cpp
  DEPS tissueq::learning nlohmann_json::nlohmann_json)

# One seed, one run, on every machine: no fused multiply-adds in the learner's
# sums (GCC contracts a*b+c into an FMA by default in C++ wherever the target has
# FMA, e.g. AArch64 or -march=native). PUBLIC because features.hpp and
# reward.hpp are inline and compile in the caller's translation units.
target_compile_options(tissueq_learning PUBLIC -ffp-contract=off)

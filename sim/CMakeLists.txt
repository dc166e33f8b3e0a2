# tissueq::sim — the simulated plant: mass-spring tissue, grasper coupling,
# scenes and the OSMesa off-screen camera. The target is real-time core (no
# exceptions): the step path allocates nothing. Scene files are read by
# tissueq::sim_io (yaml-cpp, throws SceneError) outside the core.
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

tissueq_library(sim CORE
  SOURCES
    src/tissue.cpp
    src/default_scene.cpp
    src/pinhole.cpp
    src/renderer.cpp
    src/desired.cpp
  DEPS tissueq::hal
  PRIVATE_DEPS PkgConfig::OSMESA)
# sqrt without errno lets the link loops vectorise; results are unchanged.
target_compile_options(tissueq_sim PRIVATE -fno-math-errno)

tissueq_library(sim_io
  SOURCES
    src/scene_io.cpp
    src/scene_validate.cpp
  DEPS tissueq::sim
  PRIVATE_DEPS yaml-cpp)

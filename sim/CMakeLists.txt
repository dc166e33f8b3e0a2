# tissueq::sim — the simulated plant: mass-spring tissue, grasper coupling,
# scenes and the OSMesa off-screen camera. The target is real-time core (no
# exceptions): the step path allocates nothing. Scene files are read by the
# bring-up layer (tissueq::system, system/src/scene_loader.cpp) outside the core.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

tissueq_library(sim CORE
  SOURCES
    src/tissue.cpp
    src/default_scene.cpp
    src/pinhole.cpp
    src/renderer.cpp
    src/rgba_pack.cpp
    src/region_cull.cpp
    src/cylinder_mesh.cpp
    src/desired.cpp
  DEPS tissueq::hal tissueq::kinematics
  PRIVATE_DEPS PkgConfig::OSMESA)
# sqrt without errno lets the link loops vectorise; results are unchanged.
target_compile_options(tissueq_sim PRIVATE -fno-math-errno)

# MuJoCo/OSMesa adapters, scenario runner and the saa_sim program.
# sim/render/ is its own library (saa_sim_render) so the renderer builds and is
# tested without the runner.
file(GLOB_RECURSE SAA_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cc)
add_library(saa_sim_render STATIC ${SAA_RENDER_SOURCES})
target_include_directories(saa_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(saa_sim_render PUBLIC saa_core_geometry mujoco::mujoco PkgConfig::OSMESA
  opencv_core opencv_imgproc opencv_imgcodecs)

file(GLOB_RECURSE SAA_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER SAA_SIM_SOURCES EXCLUDE REGEX "/sim/render/")
list(REMOVE_ITEM SAA_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)

# Provenance: the git commit, refreshed on every build without forcing a rebuild.
set(SAA_VERSION_CC ${PROJECT_BINARY_DIR}/generated/version.cc)
add_custom_target(saa_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SAA_VERSION_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SAA_VERSION_CC})

set(SAA_SIM_COLD_SOURCES batch.cc batch_expand.cc campaign_stats.cc cli_render.cc cli_run.cc
  cli_stereo.cc encounter.cc io.cc junit.cc metric_registry.cc metrics_schema.cc provenance.cc
  regress.cc run_lock.cc scenario.cc stats.cc taxonomy.cc world.cc yaml_reader.cc)
add_library(saa_simlib STATIC ${SAA_SIM_SOURCES} ${SAA_VERSION_CC})
add_dependencies(saa_simlib saa_version)
target_include_directories(saa_simlib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(saa_simlib PUBLIC SAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(saa_simlib PUBLIC saa_core saa_sim_render mujoco::mujoco PkgConfig::OSMESA
  opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d fcl octomap yaml-cpp nlohmann_json::nlohmann_json
  CLI11::CLI11 tinyxml2::tinyxml2)

if(SAA_SANITIZE)
  # Code that runs once per run or per batch (loading, composing the world, batch
  # bookkeeping, statistics, the command line), not per step: with the sanitizers,
  # -O0 compiles it in about half the time of the build's -O1 at no cost in run time.
  list(TRANSFORM SAA_SIM_COLD_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  set_source_files_properties(${SAA_SIM_COLD_SOURCES} PROPERTIES COMPILE_OPTIONS -O0)
endif()

add_executable(saa_sim main.cc)
target_link_libraries(saa_sim PRIVATE saa_simlib)

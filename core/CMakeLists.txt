# The simulator-free algorithms, one static library per folder (saa_core_<folder>),
# so that each part builds and is tested on its own. Never link MuJoCo or OSMesa
# here. saa_core bundles them all.
add_library(saa_core INTERFACE)
file(GLOB SAA_CORE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS SAA_CORE_DIRS)
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(sub ${dir} NAME)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${dir}/*.cc)
  if(srcs)
    add_library(saa_core_${sub} STATIC ${srcs})
    set(scope PUBLIC)
  else()
    add_library(saa_core_${sub} INTERFACE)
    set(scope INTERFACE)
  endif()
  set(SAA_CORE_SCOPE_${sub} ${scope})
  target_include_directories(saa_core_${sub} ${scope} ${PROJECT_SOURCE_DIR})
  target_link_libraries(saa_core_${sub} ${scope} Eigen3::Eigen opencv_core opencv_imgproc)
  target_link_libraries(saa_core INTERFACE saa_core_${sub})
endforeach()
# Dependencies between core folders: "user:used ...".
foreach(dep IN ITEMS "stereo:geometry" "guidance:control" "saa:stereo" "saa:grid" "saa:tracking"
                    "saa:avoid" "saa:geometry" "mapping:planning" "mapping:geometry" "trajectory:control"
                    "explore:mapping" "explore:planning" "explore:trajectory" "explore:guidance"
                    "predict:geometry" "predict:grid" "predict:avoid" "predict:control"
                    "saa:predict" "saa:guidance" "guidance:geometry"
                    "saa:util" "predict:util" "stereo:util" "grid:util" "explore:util")
  string(REPLACE ":" ";" pair ${dep})
  list(GET pair 0 user)
  list(GET pair 1 used)
  if(TARGET saa_core_${user} AND TARGET saa_core_${used})
    target_link_libraries(saa_core_${user} ${SAA_CORE_SCOPE_${user}} saa_core_${used})
  endif()
endforeach()
# The SAA's stereo threads (saa.threads).
find_package(Threads REQUIRED)
if(TARGET saa_core_saa)
  target_link_libraries(saa_core_saa ${SAA_CORE_SCOPE_saa} Threads::Threads)
endif()
# OctoMap (Debian liboctomap-dev) is the mapping folder's own dependency.
if(TARGET saa_core_mapping)
  target_link_libraries(saa_core_mapping ${SAA_CORE_SCOPE_mapping} octomap)
endif()

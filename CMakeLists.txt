cmake_minimum_required(VERSION 3.25)
project(saa_testbed LANGUAGES C CXX)

# Fixed layout: core/ is the simulator-free library, sim/ the
# MuJoCo/OSMesa adapters and the saa_sim program, tests/ everything that checks them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer, including
# float-to-int overflow, which -fsanitize=undefined leaves out; any report stops the
# program (no recovery), so a test that triggers one fails. scripts/test's second stage.
option(SAA_SANITIZE "Build with AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wpedantic)
if(SAA_SANITIZE)
  # -O1 after the build type's -O3: with the sanitizers, -O3 takes minutes per
  # Eigen-heavy file; -O1 compiles several times faster and still runs the suite.
  # UBSan's null, alignment and object-size checks are left out: AddressSanitizer
  # reports a null dereference and an out-of-bounds access itself, and x86 loads
  # unaligned data. Those three instrument every member call, so Eigen's one-line
  # accessors stay calls: with them the sanitized build took a third longer and its
  # flights spent half their time in Eigen.
  set(SAA_SANITIZERS -fsanitize=address,undefined,float-cast-overflow
                     -fno-sanitize=null,alignment,object-size)
  add_compile_options(-O1 ${SAA_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(${SAA_SANITIZERS})
endif()

find_package(mujoco REQUIRED)                 # Debian libmujoco-dev ships this config
find_package(Eigen3 REQUIRED NO_MODULE)
# Debian ships OpenCVConfig.cmake only in the libopencv-dev metapackage, which pulls
# in VTK and more; cmake/FindOpenCV.cmake finds the individual module packages.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(tinyxml2 REQUIRED)               # Debian libtinyxml2-dev: editing MJCF before composing
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_subdirectory(core)
add_subdirectory(sim)

enable_testing()
add_subdirectory(tests)

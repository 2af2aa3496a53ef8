# Finds OpenCV from Debian's per-module -dev packages (libopencv-core-dev, ...).
# Debian installs OpenCVConfig.cmake only with the libopencv-dev metapackage, which
# drags in VTK, Qt and more; this module keeps a fresh install small.
# Defines the imported targets opencv_<module> for each requested component.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCV_FOUND TRUE)
foreach(_m IN LISTS OpenCV_FIND_COMPONENTS)
  find_library(OpenCV_${_m}_LIBRARY NAMES opencv_${_m})
  if(OpenCV_${_m}_LIBRARY AND OpenCV_INCLUDE_DIR)
    if(NOT TARGET opencv_${_m})
      add_library(opencv_${_m} UNKNOWN IMPORTED)
      set_target_properties(opencv_${_m} PROPERTIES
        IMPORTED_LOCATION "${OpenCV_${_m}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIR}")
    endif()
  else()
    set(OpenCV_FOUND FALSE)
    message(STATUS "OpenCV module ${_m} not found (install libopencv-${_m}-dev)")
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCV REQUIRED_VARS OpenCV_INCLUDE_DIR OpenCV_FOUND)

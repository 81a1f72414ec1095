# The `parallax` Python module (docs/python.md): pybind11 (Debian: pybind11-dev) and the
# Python headers (python3-dev). Built where both are found; the C++ build is the same
# without them. Debian's interpreter is preferred to another python3 first on PATH, so that
# the module matches the numpy and pytest of python3-numpy and python3-pytest.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 QUIET CONFIG)
endif()
if(NOT (Python3_FOUND AND pybind11_FOUND))
  message(STATUS "parallax: pybind11 or the Python headers not found (Debian: pybind11-dev python3-dev): no Python module")
  return()
endif()
message(STATUS "parallax: pybind11 ${pybind11_VERSION} and Python ${Python3_VERSION} found: the parallax Python module")

# One unit per group of bindings, so that no unit costs more than the heaviest program's;
# NO_EXTRAS: no link-time optimization, so the link is not one more serial compile.
pybind11_add_module(parallax_python MODULE NO_EXTRAS src/module.cpp src/geometry.cpp src/vision.cpp
                    src/robots.cpp src/limits.cpp src/filters.cpp src/filters_ct.cpp src/filters_imm.cpp
                    src/servo_mono_3_5.cpp src/servo_mono_6_8.cpp src/servo_stereo_3_5.cpp
                    src/servo_stereo_6_8.cpp src/servo_point3d_3.cpp
                    src/servo_point3d_4.cpp src/servo_point3d_5.cpp src/servo_point3d_6.cpp
                    src/servo_point3d_7.cpp src/servo_point3d_8.cpp src/servo_tracking_mono_ff.cpp
                    src/servo_tracking_mono_pi.cpp src/servo_tracking_stereo_ff.cpp
                    src/servo_tracking_stereo_pi.cpp)
target_link_libraries(parallax_python PRIVATE parallax parallax_warnings)
# Robots from URDF (parallax.load_urdf) where the urdf component is built.
if(TARGET parallax::urdf)
  target_sources(parallax_python PRIVATE src/urdf.cpp)
  target_link_libraries(parallax_python PRIVATE parallax::urdf)
  target_compile_definitions(parallax_python PRIVATE PARALLAX_PYTHON_HAVE_URDF)
endif()
# Calibration files (parallax.load_camera, …) where the calib component is built.
if(TARGET parallax::calib)
  target_sources(parallax_python PRIVATE src/calib.cpp)
  target_link_libraries(parallax_python PRIVATE parallax::calib)
  target_compile_definitions(parallax_python PRIVATE PARALLAX_PYTHON_HAVE_CALIB)
endif()
# AprilTags (parallax.TagDetector) where the apriltag component is built.
if(TARGET parallax::apriltag)
  target_sources(parallax_python PRIVATE src/apriltag.cpp)
  target_link_libraries(parallax_python PRIVATE parallax::apriltag)
  target_compile_definitions(parallax_python PRIVATE PARALLAX_PYTHON_HAVE_APRILTAG)
endif()
# The catch Monte Carlo (parallax.catch_run, catch_plan) where the thesis application is built:
# its static libraries, compiled position-independent for the module (apps/thesis/).
if(PARALLAX_BUILD_THESIS)
  target_sources(parallax_python PRIVATE src/catch.cpp)
  target_link_libraries(parallax_python PRIVATE parallax_catch_runs)
  target_compile_definitions(parallax_python PRIVATE PARALLAX_PYTHON_HAVE_CATCH)
  set(PARALLAX_THESIS_PIC ON PARENT_SCOPE)
endif()
set(PARALLAX_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/parallax)
set_target_properties(parallax_python PROPERTIES OUTPUT_NAME _parallax
                      LIBRARY_OUTPUT_DIRECTORY ${PARALLAX_PYTHON_DIR})
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(parallax/${f} ${PARALLAX_PYTHON_DIR}/${f} COPYONLY)
endforeach()
set(PARALLAX_PYTHON_PATH ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(PARALLAX_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

if(PARALLAX_INSTALL)
  # Where Debian puts modules that are not tied to one Python version's directory.
  set(PARALLAX_PYTHON_INSTALL_DIR lib/python3/dist-packages/parallax CACHE STRING
      "Where `cmake --install` puts the parallax Python package, relative to the prefix")
  install(TARGETS parallax_python LIBRARY DESTINATION ${PARALLAX_PYTHON_INSTALL_DIR})
  install(FILES parallax/__init__.py parallax/__init__.pyi parallax/py.typed
          DESTINATION ${PARALLAX_PYTHON_INSTALL_DIR})
endif()

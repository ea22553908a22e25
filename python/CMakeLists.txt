# The Python package (docs/python.md): the binding _dysmal, built against Debian's python3 with
# Debian's pybind11, and the pure-Python package beside it, in build/python/dysmal/ (so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import dysmal" works after scripts/build.sh).
# A shared module needs position-independent objects: the engine is compiled once more for it,
# so that the programs keep their own objects (and their measured speed and bits).
set(Python_EXECUTABLE /usr/bin/python3)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (Debian's pybind11-dev): the Python package is not built")
  return()
endif()
# (with the shear study and the support it shares with the programs: dysmal.shear.run runs the
# shear program's own code, so its outputs are the program's, byte for byte)
add_library(dysmal_core_pic OBJECT ${DYSMAL_SOURCES} ${DYSMAL_BUILD_INFO}
  ${CMAKE_SOURCE_DIR}/support/AppSupport.cc ${CMAKE_SOURCE_DIR}/support/Presets.cc
  ${CMAKE_SOURCE_DIR}/studies/shear/ShearDriver.cc ${CMAKE_SOURCE_DIR}/studies/shear/ShearRun.cc)
add_dependencies(dysmal_core_pic dysmal_build_info)
# the kernels' flags (the top CMakeLists.txt says why): without them here the module's film
# kernel would fuse multiplies and adds, and its runs would not be the programs' bits
set_source_files_properties(${DYSMAL_KERNEL_SOURCES} PROPERTIES COMPILE_OPTIONS "${DYSMAL_KERNEL_OPTIONS}")
set_target_properties(dysmal_core_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
# In a shared object GCC assumes any global function may be interposed at load time and so
# neither inlines nor specialises calls between the engine's files; nothing interposes them here
# (bench/python_ratio.py measures what this buys).
target_compile_options(dysmal_core_pic PRIVATE -fno-semantic-interposition)
target_include_directories(dysmal_core_pic PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(dysmal_core_pic PRIVATE DYSMAL_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
target_link_libraries(dysmal_core_pic PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog
  nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB ${CMAKE_DL_LIBS})
pybind11_add_module(_dysmal _dysmal.cc)
target_link_libraries(_dysmal PRIVATE dysmal_core_pic)
set_target_properties(_dysmal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/dysmal)
# the package's Python files, copied beside the module at every build
file(GLOB DYSMAL_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dysmal/*.py)
add_custom_target(dysmal_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/python/dysmal
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${DYSMAL_PYTHON_FILES} ${CMAKE_BINARY_DIR}/python/dysmal/
  VERBATIM)
add_dependencies(_dysmal dysmal_python_files)
set(DYSMAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)

cmake_minimum_required(VERSION 3.20)
project(dysmal VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)
# sqrt as the instruction, not a call kept for errno (no code here reads errno from the maths
# library): the surface tension's per-segment lengths vectorise (the scalar sqrt loop was half
# of the tension's time: docs/performance.md). Values are unchanged: sqrt is correctly rounded either way.
add_compile_options(-fno-math-errno)

# Checks that CI runs beside the plain build (scripts/ci-checks.sh): the whole suite under
# AddressSanitizer and UndefinedBehaviorSanitizer, and libFuzzer targets (clang only).
option(DYSMAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DYSMAL_FUZZ "Build the libFuzzer targets in fuzz/ (clang), sanitizers on" OFF)
if(DYSMAL_SANITIZE OR DYSMAL_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DYSMAL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # compressed series (output.compress; README, "Dependencies")

# The engine and every module as one OBJECT library: the modules register themselves from
# static initialisers, which a static library would let the linker drop.
file(GLOB DYSMAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/engine/*.cc
  ${CMAKE_SOURCE_DIR}/forces/*.cc
  ${CMAKE_SOURCE_DIR}/integrators/*.cc
  ${CMAKE_SOURCE_DIR}/poststep/*.cc
  ${CMAKE_SOURCE_DIR}/observables/*.cc)
# The engine's commit and the digest of its sources, refreshed at every build (cmake/BuildInfo.cmake).
set(DYSMAL_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/BuildInfo.cc)
add_custom_target(dysmal_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${DYSMAL_BUILD_INFO}
          "-DTOOLCHAIN=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} sanitize=${DYSMAL_SANITIZE} fuzz=${DYSMAL_FUZZ}"
          -P ${CMAKE_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${DYSMAL_BUILD_INFO} COMMENT "" VERBATIM)
add_library(dysmal_core OBJECT ${DYSMAL_SOURCES} ${DYSMAL_BUILD_INFO})
add_dependencies(dysmal_core dysmal_build_info)
# The film law's candidate pass and the ring loops, vectorised per instruction set
# (forces/FilmKernel.cc says why each flag).
# Source properties belong to a directory: python/CMakeLists.txt sets the same ones for its copy
# of the engine, which must give the programs' bits.
set(DYSMAL_KERNEL_SOURCES ${CMAKE_SOURCE_DIR}/forces/FilmKernel.cc
  ${CMAKE_SOURCE_DIR}/forces/RingKernels.cc ${CMAKE_SOURCE_DIR}/poststep/RedistributeKernel.cc)
set(DYSMAL_KERNEL_OPTIONS "-O3;-ffp-contract=off;-fno-math-errno;-fno-trapping-math")
set_source_files_properties(${DYSMAL_KERNEL_SOURCES} PROPERTIES COMPILE_OPTIONS "${DYSMAL_KERNEL_OPTIONS}")
target_include_directories(dysmal_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(dysmal_core PRIVATE DYSMAL_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
target_link_libraries(dysmal_core PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
  Threads::Threads ZLIB::ZLIB ${CMAKE_DL_LIBS})

# What the command-line programs share and the engine does not need (application policy):
# config loading with --set, logging, exit codes, the named presets (support/).
add_library(dysmal_app_support OBJECT support/AppSupport.cc support/Presets.cc)
target_link_libraries(dysmal_app_support PUBLIC dysmal_core)

# Executables export their symbols so that plugins (dlopen'ed) find the registries.
function(dysmal_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dysmal_app_support dysmal_core Boost::program_options)
  set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)
endfunction()

dysmal_app(dysmal-run apps/run/main.cc)
# The shear study (spec section 5): its protocol, driver and outputs live with the study, not in
# the engine; the app links them in.
add_library(dysmal_shear OBJECT studies/shear/ShearDriver.cc studies/shear/ShearRun.cc)
target_link_libraries(dysmal_shear PUBLIC dysmal_app_support dysmal_core)
target_compile_definitions(dysmal_shear PRIVATE DYSMAL_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
dysmal_app(shear apps/shear/main.cc)
target_link_libraries(shear PRIVATE dysmal_shear)

# The example out-of-tree force plugin (docs/adding-a-force.md); the tests load it.
add_library(harmonic_anchor MODULE examples/plugin/harmonic_anchor.cc)
target_include_directories(harmonic_anchor PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(harmonic_anchor PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
# The example post-step module, observable and integrator (docs/adding-a-module.md); the tests
# load them.
foreach(example zero_momentum centre_of_mass heun)
  add_library(${example} MODULE examples/plugin/${example}.cc)
  target_include_directories(${example} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${example} PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
endforeach()

if(DYSMAL_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python package (python/, docs/python.md); not in the sanitizer and fuzzing builds, whose
# runtimes a plain python3 cannot load.
option(DYSMAL_PYTHON "Build the Python package (needs pybind11-dev)" ON)
if(DYSMAL_PYTHON AND NOT DYSMAL_SANITIZE AND NOT DYSMAL_FUZZ)
  add_subdirectory(python)
endif()

option(DYSMAL_BUILD_TESTS "Build the doctest suite" ON)
if(DYSMAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

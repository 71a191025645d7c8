cmake_minimum_required(VERSION 3.25)
project(pneumo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# As a subproject (add_subdirectory), only the libraries and programs by default.
option(PNEUMO_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(PNEUMO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(PNEUMO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PNEUMO_TSAN "Build with ThreadSanitizer (tests of the threaded code: ctest -L threads)" OFF)
option(PNEUMO_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(PNEUMO_WERROR "Treat warnings as errors" OFF)
if(PNEUMO_TSAN AND (PNEUMO_SANITIZE OR PNEUMO_FUZZ))
  message(FATAL_ERROR "PNEUMO_TSAN cannot be combined with PNEUMO_SANITIZE or PNEUMO_FUZZ "
                      "(ThreadSanitizer excludes AddressSanitizer): use separate build folders")
endif()
if(PNEUMO_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PNEUMO_FUZZ needs clang (libFuzzer), e.g. "
                      "CC=clang-14 CXX=clang++-14 cmake -B build-fuzz -DPNEUMO_FUZZ=ON")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(PNEUMO_WERROR)
  add_compile_options(-Werror)
endif()
# float-cast-overflow is not part of -fsanitize=undefined (gcc or clang): a double -> size_t cast
# of an absurd ratio (1e300 s / 0.004 s) is caught only with it.
set(PNEUMO_UBSAN_CHECKS undefined,float-cast-overflow)
if(PNEUMO_SANITIZE)
  add_compile_options(-fsanitize=address,${PNEUMO_UBSAN_CHECKS} -fno-omit-frame-pointer
                      -fno-sanitize-recover=${PNEUMO_UBSAN_CHECKS})
  add_link_options(-fsanitize=address,${PNEUMO_UBSAN_CHECKS})
endif()
if(PNEUMO_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# Every library is instrumented for coverage and sanitized; only the fuzz targets link libFuzzer's
# main (fuzz/CMakeLists.txt).
if(PNEUMO_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,${PNEUMO_UBSAN_CHECKS}
                      -fno-sanitize-recover=${PNEUMO_UBSAN_CHECKS} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,${PNEUMO_UBSAN_CHECKS})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_compile_definitions(PNEUMO_VERSION="${PROJECT_VERSION}")

# Stages: apps -> stages -> model, no cycles. A stage folder joins the build once it has sources.
include(cmake/pneumo_library.cmake)
add_subdirectory(model)
add_subdirectory(rig)
foreach(stage identify synthesize runtime)
  file(GLOB stage_sources ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/src/*.cpp)
  if(stage_sources)
    add_subdirectory(${stage})
  endif()
endforeach()
add_subdirectory(validate)
add_subdirectory(tune)
add_subdirectory(apps)

# The package: find_package(pneumo [COMPONENTS ...]) on the installed tree (README, "Use as a
# library"); tests/consumer builds a project against it.
include(CMakePackageConfigHelpers)
get_property(PNEUMO_EXPORTED_COMPONENTS GLOBAL PROPERTY PNEUMO_EXPORTED_COMPONENTS)
pneumo_package_dependencies()
set(PNEUMO_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/pneumo/data)
configure_package_config_file(cmake/pneumoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pneumoConfig.cmake
  INSTALL_DESTINATION ${PNEUMO_INSTALL_CMAKEDIR}
  PATH_VARS PNEUMO_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pneumoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pneumoConfig.cmake
  ${PROJECT_BINARY_DIR}/pneumoConfigVersion.cmake
  DESTINATION ${PNEUMO_INSTALL_CMAKEDIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The sample data (models, gains, logs, trajectories) the README's examples use.
install(DIRECTORY data/ DESTINATION ${PNEUMO_INSTALL_DATADIR} PATTERN regenerate.sh EXCLUDE)

if(PNEUMO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(python)
if(PNEUMO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(PNEUMO_FUZZ)
  add_subdirectory(fuzz)
endif()

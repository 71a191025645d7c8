# The Python module `pneumo` (pybind11): the formats, one closed loop as NumPy arrays, and the
# stages with the CLI's options and JSON. Built when pybind11 and a Python 3 with NumPy are found.
option(PNEUMO_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ON)
if(NOT PNEUMO_PYTHON)
  return()
endif()
# A sanitized module cannot be loaded by an uninstrumented interpreter.
if(PNEUMO_TSAN OR PNEUMO_FUZZ OR PNEUMO_SANITIZE)
  message(STATUS "pneumo: Python module not built in a sanitizer or fuzz build")
  return()
endif()

# The interpreter: Debian's /usr/bin/python3 (the one python3-dev, python3-numpy and pybind11-dev
# are for) before whatever python3 comes first on PATH (a pyenv or venv Python may lack NumPy or
# its headers). -DPython3_EXECUTABLE=... overrides.
if(NOT Python3_EXECUTABLE)
  find_program(PNEUMO_PATH_PYTHON3 python3)
  foreach(candidate /usr/bin/python3 ${PNEUMO_PATH_PYTHON3})
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE no_numpy
                      OUTPUT_QUIET ERROR_QUIET)
      if(no_numpy EQUAL 0)
        set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "Python 3 the module is built for")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "pneumo: Python module NOT built: needs pybind11 and a Python 3 with its headers "
                  "and NumPy (Debian: apt-get install pybind11-dev python3-dev python3-numpy, or "
                  "scripts/install-deps.sh); -DPNEUMO_PYTHON=OFF silences this")
  return()
endif()
message(STATUS "pneumo: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# The static stage libraries go into a shared object.
set_target_properties(pneumo_model pneumo_rig pneumo_identify pneumo_synthesize pneumo_validate
                      pneumo_tune PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB PNEUMO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The CLI's own code for what the module runs as the CLI does: the stage commands (each chooses
# its inputs' defaults, computes, writes its files and builds its `--json` document), the
# metrics' JSON, the stale-block check, input checks.
set(PNEUMO_CLI_REUSED ${PROJECT_SOURCE_DIR}/apps/pneumo/tune_command.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/identify_command.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/synthesize_command.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/check_gains_command.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/validate_command.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/validate_shards.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/text_to_stderr.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/metrics_output.cpp ${PROJECT_SOURCE_DIR}/apps/pneumo/verdicts.cpp
    ${PROJECT_SOURCE_DIR}/apps/pneumo/input_checks.cpp
    # tune and validate ask for the process group's distribution: none in Python (no MPI here).
    ${PROJECT_SOURCE_DIR}/apps/pneumo/process_group.cpp)
# NO_EXTRAS: no link-time optimization (minutes of serial LTRANS for a module that only calls the
# stage libraries).
pybind11_add_module(pneumo_python NO_EXTRAS ${PNEUMO_PYTHON_SOURCES} ${PNEUMO_CLI_REUSED})
set_target_properties(pneumo_python PROPERTIES OUTPUT_NAME pneumo
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pneumo_module)
target_include_directories(pneumo_python PRIVATE ${PROJECT_SOURCE_DIR}/apps/pneumo)
target_link_libraries(pneumo_python PRIVATE pneumo::identify pneumo::synthesize pneumo::tune
                      pneumo::validate pneumo_cli_checks Python3::NumPy)
target_compile_definitions(pneumo_python PRIVATE PNEUMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Debian's layout (lib/python3/dist-packages); -DPNEUMO_PYTHON_INSTALL_DIR=... for another.
set(PNEUMO_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS pneumo_python LIBRARY DESTINATION ${PNEUMO_PYTHON_INSTALL_DIR})

if(PNEUMO_BUILD_TESTS)
  set(PNEUMO_PYTHON_ENV PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/pneumo_module
      TMPDIR=${PROJECT_BINARY_DIR}/test-tmp PNEUMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      PNEUMO_CLI=$<TARGET_FILE:pneumo> MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1)
  file(GLOB PNEUMO_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${PNEUMO_PYTHON_TESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python3_EXECUTABLE} -m unittest -v ${test_name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${test_name} PROPERTIES ENVIRONMENT "${PNEUMO_PYTHON_ENV}" LABELS python)
  endforeach()
endif()

# One step of the package tests (tests/CMakeLists.txt registers each as a ctest test):
#   install        cmake --install the build tree into WORK_DIR/prefix; the files are there and
#                  the installed pneumo runs
#   model-runtime  tests/consumer against that prefix with find_package(pneumo COMPONENTS model
#                  runtime), where no solver can be found: find_package of Ceres, NLopt, Eigen3
#                  and Boost disabled, and pkg-config seeing libsodium but not ipopt
#   solvers        the same project also using identify, validate and tune (find_package finds
#                  their solvers); runs solvers_consumer
#   add-subdirectory  tests/consumer with pneumo's source through add_subdirectory: the consumer's
#                  source compiles (C++20 and the include folders from the targets)
#   unknown-component  find_package(pneumo REQUIRED COMPONENTS model bogus) against that prefix
#                  fails, naming bogus and listing the installation's components
# cmake -DSTEP=... -DPNEUMO_SOURCE_DIR=... -DPNEUMO_BINARY_DIR=... -DWORK_DIR=... -DVERSION=...
#   -DGENERATOR=... -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] -DBUILD_TYPE=...
#   -DMODEL_LIBRARY=libpneumo_model.a -DBINDIR=... -DINCLUDEDIR=... -DLIBDIR=... -DDATADIR=...
#   -DDOCDIR=... -P this file   (the last five: the build's CMAKE_INSTALL_*DIR, prefix-relative)
cmake_minimum_required(VERSION 3.25)

set(prefix ${WORK_DIR}/prefix)
set(consumer_source ${PNEUMO_SOURCE_DIR}/tests/consumer)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "${command}\n${out}\nexited with ${rc}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# Configures tests/consumer in WORK_DIR/NAME with the given cache entries (after `env` and its
# assignments, if the first argument is ENV), builds TARGET and runs it.
function(consumer name target)
  set(env "")
  if(ARGV2 STREQUAL "ENV")
    list(SUBLIST ARGN 1 1 env)
    list(SUBLIST ARGN 2 -1 cache)
  else()
    set(cache ${ARGN})
  endif()
  set(dir ${WORK_DIR}/${name})
  file(REMOVE_RECURSE ${dir})
  set(launcher "")
  if(CXX_LAUNCHER)
    set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
  endif()
  run(${CMAKE_COMMAND} -E env ${env} ${CMAKE_COMMAND} -S ${consumer_source} -B ${dir}
      -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher}
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} ${cache})
  message("${run_output}")
  run(${CMAKE_COMMAND} --build ${dir} --target ${target} -j 2)
  run(${dir}/${target})
  message("${run_output}")
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${prefix})
  run(${CMAKE_COMMAND} --install ${PNEUMO_BINARY_DIR} --prefix ${prefix})
  foreach(file
      ${BINDIR}/pneumo ${BINDIR}/pneumo-rig
      ${BINDIR}/pneumo-run
      ${INCLUDEDIR}/pneumo/model/law.hpp
      ${INCLUDEDIR}/pneumo/runtime/session.hpp
      ${INCLUDEDIR}/pneumo/identify/identify.hpp
      ${LIBDIR}/${MODEL_LIBRARY}
      ${LIBDIR}/cmake/pneumo/pneumoConfig.cmake
      ${LIBDIR}/cmake/pneumo/pneumoConfigVersion.cmake
      ${LIBDIR}/cmake/pneumo/pneumo-model-targets.cmake
      ${DATADIR}/pneumo/data/nominal_model.json
      ${DATADIR}/pneumo/data/logs/tracking_47kg_validation.csv
      ${DOCDIR}/LICENSE)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "cmake --install put no ${file} in ${prefix}")
    endif()
  endforeach()
  run(${prefix}/${BINDIR}/pneumo --version)
  if(NOT run_output MATCHES "${VERSION}")
    message(FATAL_ERROR "installed pneumo --version says '${run_output}', not ${VERSION}")
  endif()
elseif(STEP STREQUAL "model-runtime")
  # A pkg-config search path with libsodium's .pc file alone: ipopt is not to be found.
  run(pkg-config --variable=pcfiledir libsodium)
  string(STRIP "${run_output}" pcfiledir)
  file(REMOVE_RECURSE ${WORK_DIR}/pkgconfig)
  file(COPY ${pcfiledir}/libsodium.pc DESTINATION ${WORK_DIR}/pkgconfig)
  consumer(model-runtime model_runtime_consumer
    ENV "PKG_CONFIG_LIBDIR=${WORK_DIR}/pkgconfig"
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON)
elseif(STEP STREQUAL "solvers")
  consumer(solvers solvers_consumer -DCMAKE_PREFIX_PATH=${prefix} -DCONSUMER_SOLVERS=ON)
elseif(STEP STREQUAL "add-subdirectory")
  # Configured, then only the consumer's own source compiled with the command CMake gives it:
  # whether the C++20 and include folders of pneumo::model and pneumo::runtime reach a target
  # that asks for no standard. (Building pneumo's libraries again would add minutes; their
  # links are the installed package's, checked above.)
  set(dir ${WORK_DIR}/add-subdirectory)
  file(REMOVE_RECURSE ${dir})
  run(${CMAKE_COMMAND} -S ${consumer_source} -B ${dir} -G ${GENERATOR}
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DPNEUMO_SOURCE_DIR=${PNEUMO_SOURCE_DIR})
  file(READ ${dir}/compile_commands.json commands)
  string(JSON count LENGTH "${commands}")
  math(EXPR last "${count} - 1")
  set(command "")
  foreach(i RANGE ${last})
    string(JSON file GET "${commands}" ${i} file)
    if(file MATCHES "tests/consumer/model_runtime_consumer.cpp$")
      string(JSON command GET "${commands}" ${i} command)
      string(JSON directory GET "${commands}" ${i} directory)
    endif()
  endforeach()
  if(NOT command MATCHES " -std=(c|gnu)\\+\\+20( |$)")
    message(FATAL_ERROR "model_runtime_consumer.cpp is not compiled as C++20: ${command}")
  endif()
  separate_arguments(command UNIX_COMMAND "${command}")
  execute_process(COMMAND ${command} WORKING_DIRECTORY ${directory}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "model_runtime_consumer.cpp does not compile through add_subdirectory:\n"
                        "${out}")
  endif()
  list(JOIN command " " command)
  message("model_runtime_consumer.cpp compiles through add_subdirectory: ${command}")
elseif(STEP STREQUAL "unknown-component")
  # A project of its own (no language: only find_package runs), written here.
  set(dir ${WORK_DIR}/unknown-component)
  file(REMOVE_RECURSE ${dir})
  file(WRITE ${dir}/src/CMakeLists.txt
       "cmake_minimum_required(VERSION 3.20)\nproject(unknown_component LANGUAGES NONE)\n"
       "find_package(pneumo 0.1 REQUIRED COMPONENTS model bogus)\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${dir}/src -B ${dir}/build -G ${GENERATOR}
                          -DCMAKE_PREFIX_PATH=${prefix}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "find_package(pneumo REQUIRED COMPONENTS model bogus) succeeded:\n${out}")
  endif()
  # CMake wraps the message's lines; the words are matched across any whitespace.
  string(REGEX REPLACE "[ \t\r\n]+" " " flat "${out}")
  foreach(expected "pneumo has no component bogus" "the components of this installation: model, rig")
    string(FIND "${flat}" "${expected}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "find_package of an unknown component does not say '${expected}':\n${out}")
    endif()
  endforeach()
  message("find_package(pneumo REQUIRED COMPONENTS model bogus) fails saying:\n${out}")
else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()

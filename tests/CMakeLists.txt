include(GoogleTest)

# The tests that run threads (label `threads`): the Monte Carlo's thread pool (validate, and tune
# through it), the branch-and-bound's (synthesize) and the runtime's logger thread, on the
# in-process benches (simulated time). The ThreadSanitizer build (PNEUMO_TSAN) builds only these
# stages and discovers only these tests: `ctest -L threads`.
set(PNEUMO_THREAD_TESTS_validate "Validation.SameSeedGivesIdenticalResultsOnOneAndTwoThreads:Distribution.*")
set(PNEUMO_THREAD_TESTS_tune "TuneEvaluate.*")
set(PNEUMO_THREAD_TESTS_synthesize "BbarBounds.*:CertifiedBounds.AreTheSameOnOneTwoAndThreeThreads")
set(PNEUMO_THREAD_TESTS_runtime "Controller.*:LinkSafety.*:CommandLag.*:SessionStart.*")

# Each build tree's tests write under their own temporary directory, so two test runs from two
# clones at once cannot clobber each other's files (std::filesystem::temp_directory_path reads it).
set(PNEUMO_TEST_TMPDIR ${PROJECT_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${PNEUMO_TEST_TMPDIR})

# One test executable per stage folder: tests/<stage>/*_test.cpp -> pneumo_<stage>_tests.
function(pneumo_add_tests stage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT sources)
    return()
  endif()
  if(PNEUMO_TSAN AND NOT DEFINED PNEUMO_THREAD_TESTS_${stage})
    return()
  endif()
  add_executable(pneumo_${stage}_tests ${sources})
  target_link_libraries(pneumo_${stage}_tests PRIVATE ${ARGN} GTest::gmock GTest::gtest_main)
  target_include_directories(pneumo_${stage}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(pneumo_${stage}_tests PRIVATE
    PNEUMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PNEUMO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(PNEUMO_TSAN)
    gtest_discover_tests(pneumo_${stage}_tests DISCOVERY_TIMEOUT 60
                         TEST_FILTER "${PNEUMO_THREAD_TESTS_${stage}}"
                         PROPERTIES LABELS threads ENVIRONMENT TMPDIR=${PNEUMO_TEST_TMPDIR})
  # Real-time loopback tests keep their 4 ms deadlines only when nothing runs beside them.
  elseif(stage STREQUAL "runtime")
    gtest_discover_tests(pneumo_${stage}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES RUN_SERIAL TRUE LABELS realtime
                         ENVIRONMENT TMPDIR=${PNEUMO_TEST_TMPDIR})
  else()
    gtest_discover_tests(pneumo_${stage}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT TMPDIR=${PNEUMO_TEST_TMPDIR})
  endif()
endfunction()

pneumo_add_tests(model pneumo::model)
pneumo_add_tests(rig pneumo::rig)
pneumo_add_tests(validate pneumo::validate)
pneumo_add_tests(apps pneumo::model)
foreach(stage identify synthesize tune runtime)
  if(TARGET pneumo::${stage})
    pneumo_add_tests(${stage} pneumo::${stage} pneumo::rig)
  endif()
endforeach()

# Tuning on the sample data, ~10^4 closed loops a test: built and run in the Release phase only
# (the sanitizer phase tests tune's code on the short cases of tests/tune).
option(PNEUMO_SLOW_TESTS "Build the whole-box tuning tests (tests/tune_slow)" ON)
if(PNEUMO_SLOW_TESTS AND TARGET pneumo::tune)
  pneumo_add_tests(tune_slow pneumo::tune pneumo::rig)
  if(TARGET pneumo_tune_slow_tests)
    add_dependencies(pneumo_tune_slow_tests pneumo pneumo-run)
  endif()
endif()
# Held-out fidelity over four rig configurations: 6 identifications a rig (the lag ignored,
# scanned at about ten fits, fitted with the model), 50-110 s a test.
if(PNEUMO_SLOW_TESTS AND TARGET pneumo::identify)
  pneumo_add_tests(identify_heldout pneumo::identify pneumo::rig)
endif()

# README.md's example blocks, run and compared by scripts/readme-examples.py (stdlib Python 3).
# ReadmeExamples.CheckerCanFail feeds it fragments whose outputs are known (any build);
# ReadmeExamples.Check runs every block of README.md (~3 min: tune and the pipeline), in the
# Release phase only: the sanitizer phases build with PNEUMO_SLOW_TESTS=OFF.
find_program(PNEUMO_TESTS_PYTHON3 NAMES python3)
if(PNEUMO_TESTS_PYTHON3 AND TARGET pneumo AND TARGET pneumo-rig AND TARGET pneumo-run)
  add_test(NAME ReadmeExamples.CheckerCanFail
           COMMAND ${PNEUMO_TESTS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples/checker_test.py
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(ReadmeExamples.CheckerCanFail PROPERTIES
    ENVIRONMENT "TMPDIR=${PNEUMO_TEST_TMPDIR};PYTHONDONTWRITEBYTECODE=1")
  if(PNEUMO_SLOW_TESTS AND NOT PNEUMO_SANITIZE AND NOT PNEUMO_TSAN AND TARGET pneumo::tune)
    add_test(NAME ReadmeExamples.Check
             COMMAND ${PNEUMO_TESTS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/readme-examples.py
                     --check --build ${PROJECT_BINARY_DIR})
    set_tests_properties(ReadmeExamples.Check PROPERTIES LABELS "slow;readme" TIMEOUT 1800
      ENVIRONMENT "TMPDIR=${PNEUMO_TEST_TMPDIR}")
  endif()
endif()

# The end-to-end tests run the CLIs: build them first.
if(TARGET pneumo_apps_tests)
  add_dependencies(pneumo_apps_tests pneumo)
  foreach(cli pneumo-rig pneumo-run)
    if(TARGET ${cli})
      add_dependencies(pneumo_apps_tests ${cli})
    endif()
  endforeach()
endif()

# The runtime's end-to-end tests run pneumo-rig serve and pneumo-run (not among the `threads`
# tests of the ThreadSanitizer build).
if(TARGET pneumo_runtime_tests AND NOT PNEUMO_TSAN)
  add_dependencies(pneumo_runtime_tests pneumo-run pneumo-rig)
endif()

# validate's figure helpers (the zoom window, the ranges that hold a spec limit) are private.
if(TARGET pneumo_validate_tests)
  target_include_directories(pneumo_validate_tests PRIVATE ${PROJECT_SOURCE_DIR}/validate/src)
endif()

# mpirun -n 2 pneumo validate|tune against one process (label `mpi`: OpenMPI's own allocations
# are leaks by LeakSanitizer's standards, so the ASan phase leaves these out: ctest -LE mpi).
if(TARGET pneumo::validate_mpi AND MPIEXEC_EXECUTABLE AND NOT PNEUMO_TSAN)
  add_executable(pneumo_mpi_tests mpi/mpirun_test.cpp)
  target_link_libraries(pneumo_mpi_tests PRIVATE GTest::gmock GTest::gtest_main)
  target_include_directories(pneumo_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(pneumo_mpi_tests PRIVATE
    PNEUMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PNEUMO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PNEUMO_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(pneumo_mpi_tests pneumo)
  gtest_discover_tests(pneumo_mpi_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS mpi RUN_SERIAL TRUE ENVIRONMENT TMPDIR=${PNEUMO_TEST_TMPDIR})
endif()

# The identify CLI smoke tests run `pneumo identify`; other identify tests check private pieces
# (the analytic segment Jacobian against Ceres' autodiff).
if(TARGET pneumo_identify_tests)
  add_dependencies(pneumo_identify_tests pneumo)
  find_package(Ceres REQUIRED)
  target_include_directories(pneumo_identify_tests PRIVATE ${PROJECT_SOURCE_DIR}/identify/src)
  target_link_libraries(pneumo_identify_tests PRIVATE Ceres::ceres)
endif()

# The sanitizer build checks that its UBSan catches an out-of-range double -> integer cast
# (-fsanitize=float-cast-overflow is not part of -fsanitize=undefined).
if(PNEUMO_SANITIZE)
  add_executable(pneumo_float_cast_overflow_check sanitizer/float_cast_overflow_check.cpp)
  add_test(NAME Sanitizer.FloatCastOverflowIsReported COMMAND pneumo_float_cast_overflow_check)
  set_tests_properties(Sanitizer.FloatCastOverflowIsReported PROPERTIES
    PASS_REGULAR_EXPRESSION "outside the range of representable values")
endif()

# The package (cmake/pneumoConfig.cmake.in): the build tree installed into a staging prefix, then
# tests/consumer built and run against it (model + runtime where no solver can be found; with
# identify, validate and tune) and through add_subdirectory. Label `package`; after a build of
# every target (cmake --install needs them all). Not in the sanitizer builds, whose libraries a
# plain consumer cannot link.
if(NOT PNEUMO_SANITIZE AND NOT PNEUMO_TSAN AND NOT PNEUMO_FUZZ)
  set(PNEUMO_CONSUMER_WORK_DIR ${PNEUMO_TEST_TMPDIR}/consumer)
  foreach(step install model-runtime solvers add-subdirectory unknown-component)
    add_test(NAME Package.${step} COMMAND ${CMAKE_COMMAND}
      -DSTEP=${step} -DPNEUMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DPNEUMO_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${PNEUMO_CONSUMER_WORK_DIR} -DVERSION=${PROJECT_VERSION}
      -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DMODEL_LIBRARY=$<TARGET_FILE_NAME:pneumo_model>
      -DBINDIR=${CMAKE_INSTALL_BINDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
      -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DDATADIR=${CMAKE_INSTALL_DATADIR}
      -DDOCDIR=${CMAKE_INSTALL_DOCDIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
    set_tests_properties(Package.${step} PROPERTIES LABELS package TIMEOUT 600)
  endforeach()
  set_tests_properties(Package.install PROPERTIES FIXTURES_SETUP pneumo_installed)
  set_tests_properties(Package.model-runtime Package.solvers Package.unknown-component PROPERTIES
    FIXTURES_REQUIRED pneumo_installed)
endif()

include(GoogleTest)

# One test executable per stage folder: tests/<stage>/*_test.cpp -> pneumo_<stage>_tests.
function(pneumo_add_tests stage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(pneumo_${stage}_tests ${sources})
  target_link_libraries(pneumo_${stage}_tests PRIVATE ${ARGN} GTest::gmock GTest::gtest_main)
  target_include_directories(pneumo_${stage}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(pneumo_${stage}_tests PRIVATE
    PNEUMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PNEUMO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Real-time loopback tests keep their 4 ms deadlines only when nothing runs beside them.
  if(stage STREQUAL "runtime")
    gtest_discover_tests(pneumo_${stage}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES RUN_SERIAL TRUE LABELS realtime)
  else()
    gtest_discover_tests(pneumo_${stage}_tests DISCOVERY_TIMEOUT 60)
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
  add_dependencies(pneumo_tune_slow_tests pneumo pneumo-run)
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

# The runtime's end-to-end tests run pneumo-rig serve and pneumo-run.
if(TARGET pneumo_runtime_tests)
  add_dependencies(pneumo_runtime_tests pneumo-run pneumo-rig)
endif()

# The identify CLI smoke tests run `pneumo identify`; other identify tests check private pieces
# (the analytic segment Jacobian against Ceres' autodiff).
if(TARGET pneumo_identify_tests)
  add_dependencies(pneumo_identify_tests pneumo)
  find_package(Ceres REQUIRED)
  target_include_directories(pneumo_identify_tests PRIVATE ${PROJECT_SOURCE_DIR}/identify/src)
  target_link_libraries(pneumo_identify_tests PRIVATE Ceres::ceres)
endif()

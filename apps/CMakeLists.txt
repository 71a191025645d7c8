file(GLOB PNEUMO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pneumo/*.cpp)
add_executable(pneumo ${PNEUMO_CLI_SOURCES})
target_link_libraries(pneumo PRIVATE pneumo::validate CLI11::CLI11)

file(GLOB PNEUMO_RIG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pneumo_rig/*.cpp)
if(PNEUMO_RIG_CLI_SOURCES)
  add_executable(pneumo-rig ${PNEUMO_RIG_CLI_SOURCES})
  target_link_libraries(pneumo-rig PRIVATE pneumo::rig CLI11::CLI11)
endif()

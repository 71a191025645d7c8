find_package(NLopt REQUIRED)
file(GLOB PNEUMO_VALIDATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pneumo_validate ${PNEUMO_VALIDATE_SOURCES})
add_library(pneumo::validate ALIAS pneumo_validate)
target_link_libraries(pneumo_validate PUBLIC pneumo::model pneumo::rig
  PRIVATE NLopt::nlopt Threads::Threads)
pneumo_export_library(validate)

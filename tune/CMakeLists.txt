find_package(NLopt REQUIRED)
file(GLOB PNEUMO_TUNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pneumo_tune ${PNEUMO_TUNE_SOURCES})
add_library(pneumo::tune ALIAS pneumo_tune)
target_link_libraries(pneumo_tune PUBLIC pneumo::model pneumo::validate pneumo::synthesize
  PRIVATE NLopt::nlopt)
pneumo_export_library(tune)

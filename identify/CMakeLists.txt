find_package(Ceres REQUIRED)
file(GLOB PNEUMO_IDENTIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pneumo_identify ${PNEUMO_IDENTIFY_SOURCES})
add_library(pneumo::identify ALIAS pneumo_identify)
target_link_libraries(pneumo_identify PUBLIC pneumo::model
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:Eigen3::Eigen>)
pneumo_export_library(identify)

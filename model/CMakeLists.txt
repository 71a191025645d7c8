file(GLOB PNEUMO_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pneumo_model ${PNEUMO_MODEL_SOURCES})
add_library(pneumo::model ALIAS pneumo_model)
# nlohmann::json is in the public headers; Eigen is not (rig and identify link it themselves).
target_link_libraries(pneumo_model PUBLIC nlohmann_json::nlohmann_json)
# libsodium: SHA-256 of the bindings, Ed25519 of the signatures. Its types stay out of the headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
target_link_libraries(pneumo_model PRIVATE PkgConfig::SODIUM)
pneumo_export_library(model)

# The install and export rules every stage library shares (the package config:
# cmake/pneumoConfig.cmake.in).
#
# Each library is a component pneumo::STAGE with its own export file, so that a consumer loads
# and finds the dependencies of only the components it asks for. The libraries are static (the
# default): CMake then exports their PRIVATE link dependencies as $<LINK_ONLY:...>, which a
# consumer must be able to resolve at configure time; the config file finds exactly those for
# each component. That is why model and runtime need no solver: they link none (libsodium,
# nlohmann_json, Threads only). Header-only private dependencies (Eigen, Boost) are linked as
# $<BUILD_INTERFACE:...>: a static library needs nothing of them at link time, so they are not
# exported at all.
include(GNUInstallDirs)
set(PNEUMO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pneumo)

# Called in a stage folder once pneumo_STAGE exists with its links: C++20 and the include folder
# as usage requirements, then the library, its headers and its export file installed.
function(pneumo_export_library stage)
  set(target pneumo_${stage})
  # Public headers use std::span and other C++20: a consumer's own target must compile as C++20.
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${stage})
  install(TARGETS ${target} EXPORT pneumo-${stage}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT pneumo-${stage}-targets NAMESPACE pneumo::
    DESTINATION ${PNEUMO_INSTALL_CMAKEDIR})
  set_property(GLOBAL APPEND PROPERTY PNEUMO_EXPORTED_COMPONENTS ${stage})
endfunction()

# How the package config finds each package a stage library links (keyed by the linked target
# as a C identifier). A library that links anything else stops the configure: say here how.
set(PNEUMO_FIND_nlohmann_json__nlohmann_json "find_dependency(nlohmann_json 3.10)")
set(PNEUMO_FIND_Threads__Threads "find_dependency(Threads)")
set(PNEUMO_FIND_Ceres__ceres "find_dependency(Ceres)")
set(PNEUMO_FIND_NLopt__nlopt "find_dependency(NLopt)")
set(PNEUMO_FIND_PkgConfig__SODIUM "_pneumo_pkg_dependency(SODIUM libsodium)")
set(PNEUMO_FIND_PkgConfig__IPOPT "_pneumo_pkg_dependency(IPOPT ipopt)")

# After every stage: the code of pneumoConfig.cmake that says, for each component, which
# components it links (PNEUMO_COMPONENT_LINKS) and how to find the packages it links
# (PNEUMO_FIND_DEPENDENCIES), both read off the libraries' own link lists.
function(pneumo_package_dependencies)
  get_property(components GLOBAL PROPERTY PNEUMO_EXPORTED_COMPONENTS)
  set(links_code "")
  set(find_code "")
  set(seen "")
  foreach(component IN LISTS components)
    get_target_property(links pneumo_${component} LINK_LIBRARIES)
    set(internal "")
    set(find "")
    foreach(link IN LISTS links)
      string(MAKE_C_IDENTIFIER "${link}" key)
      if(link MATCHES "^\\$<BUILD_INTERFACE:")
        continue()  # header-only, not exported
      elseif(link MATCHES "^pneumo::(.+)$")
        # The config loads the components in this order: what one links must come before it.
        if(NOT CMAKE_MATCH_1 IN_LIST seen)
          message(FATAL_ERROR "pneumo_${component} links ${link}, added after it: reorder the "
                              "stages' add_subdirectory in CMakeLists.txt")
        endif()
        list(APPEND internal ${CMAKE_MATCH_1})
      elseif(DEFINED PNEUMO_FIND_${key})
        string(APPEND find "    ${PNEUMO_FIND_${key}}\n")
      else()
        message(FATAL_ERROR "pneumo_${component} links ${link}: say in "
                            "cmake/pneumo_library.cmake how the package config finds it")
      endif()
    endforeach()
    list(JOIN internal " " internal)
    string(APPEND links_code "set(_pneumo_links_${component} ${internal})\n")
    list(APPEND seen ${component})
    if(find_code STREQUAL "")
      string(APPEND find_code "  if")
    else()
      string(APPEND find_code "  elseif")
    endif()
    string(APPEND find_code "(_pneumo_component STREQUAL \"${component}\")\n${find}")
  endforeach()
  string(APPEND find_code "  endif()")
  set(PNEUMO_COMPONENT_LINKS "${links_code}" PARENT_SCOPE)
  set(PNEUMO_FIND_DEPENDENCIES "${find_code}" PARENT_SCOPE)
endfunction()

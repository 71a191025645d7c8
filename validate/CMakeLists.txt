find_package(NLopt REQUIRED)
file(GLOB PNEUMO_VALIDATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pneumo_validate ${PNEUMO_VALIDATE_SOURCES})
add_library(pneumo::validate ALIAS pneumo_validate)
target_link_libraries(pneumo_validate PUBLIC pneumo::model pneumo::rig
  PRIVATE NLopt::nlopt Threads::Threads)
pneumo_export_library(validate)

# The MPI implementation of Distribution (validate/mpi/), for the programs that distribute their
# runs over MPI ranks; only what links pneumo::validate_mpi links MPI.
option(PNEUMO_MPI "Build the MPI distribution of the Monte Carlo when MPI (libopenmpi-dev) is found" ON)
if(PNEUMO_MPI AND NOT PNEUMO_FUZZ)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  add_library(pneumo_validate_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/src/mpi_distribution.cpp)
  add_library(pneumo::validate_mpi ALIAS pneumo_validate_mpi)
  target_include_directories(pneumo_validate_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mpi/include)
  target_link_libraries(pneumo_validate_mpi PUBLIC pneumo::validate PRIVATE MPI::MPI_CXX)
  message(STATUS "pneumo: MPI found (${MPI_CXX_LIBRARIES}): mpirun -n P pneumo validate|tune distributes the runs")
else()
  message(STATUS "pneumo: no MPI (or PNEUMO_MPI=OFF): pneumo runs on one process; --shard/--merge work without it")
endif()

# The MPI implementation of core's WorkGroup, for the command line only (GRASPMAP_MPI): a static
# library outside the installed modules, so neither the library nor the Python module links MPI.
add_library(graspmap_distributed STATIC mpi_work_group.cpp)
target_include_directories(graspmap_distributed PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(graspmap_distributed PUBLIC graspmap::core PRIVATE MPI::MPI_C)
set_target_properties(graspmap_distributed PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(graspmap_distributed PRIVATE ${GRASPMAP_WARNINGS})
# The C API only: Open MPI's mpi.h would otherwise pull in its deprecated C++ bindings.
target_compile_definitions(graspmap_distributed PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

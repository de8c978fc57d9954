# the processes of a run: one, or mpirun's ranks (openmpi), with gather / all-ok / broadcast
find_package(MPI REQUIRED COMPONENTS C)
add_library(pushtamp_distributed group.cpp)
target_link_libraries(pushtamp_distributed PUBLIC pushtamp_common PRIVATE MPI::MPI_C)

find_package(benchmark REQUIRED)

# Google Benchmark kernels: the contact law and the neighbour-list build.
add_executable(bench_kernels kernels.cpp)
target_link_libraries(bench_kernels PRIVATE granum::core benchmark::benchmark)

# Whole-step throughput on the peers' dense lattice case (the peers' LIGGGHTS case; bench/README.md).
add_executable(bench_throughput throughput.cpp)
target_link_libraries(bench_throughput PRIVATE granum::core)

# What a loop hand-over costs: the step's thread team against OpenMP (bench/README.md, "Threads").
add_executable(bench_team team.cpp)
target_link_libraries(bench_team PRIVATE granum::core)


# Surface reconstruction: Cocone, Crust, Advancing Front and Poisson on the shared meshes (RESULTS.md).
add_executable(bench_reconstruct bench_reconstruct.cpp)
target_link_libraries(bench_reconstruct PRIVATE tessa_test_support)
target_compile_definitions(bench_reconstruct PRIVATE TESSA_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")

# Packing: tile coverage on surfaces, density in a cube, against random sequential placement (RESULTS.md).
add_executable(bench_pack bench_pack.cpp)
target_link_libraries(bench_pack PRIVATE tessa_test_support)

# Isotropic remeshing: Tessa against CGAL at the same vertex counts; bench/remesh.sh adds Blender's voxel remesher.
add_executable(bench_remesh bench_remesh.cpp)
target_link_libraries(bench_remesh PRIVATE tessa_core tessa_cgal)

# The restricted Voronoi diagram alone: time per RVD and cell moments with 1 and all threads (RESULTS.md).
add_executable(bench_rvd bench_rvd.cpp)
target_link_libraries(bench_rvd PRIVATE tessa_core TBB::tbb)

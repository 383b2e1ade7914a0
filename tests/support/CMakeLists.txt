# Meshes and checks that the native tests and the benchmarks share.
add_library(tessa_test_support STATIC shapes.cpp placed_meshes.cpp)
target_include_directories(tessa_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessa_test_support PUBLIC tessa_core tessa_cgal)

find_package(GTest REQUIRED)
file(GLOB TESSA_NATIVE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tessa_tests ${TESSA_NATIVE_TESTS} test_support.cpp)
target_link_libraries(tessa_tests PRIVATE tessa_test_support GTest::gtest_main)
# The packing's linear programs and solid shapes are tested through their private headers.
target_include_directories(tessa_tests PRIVATE ${PROJECT_SOURCE_DIR}/native/core/src)
target_compile_definitions(tessa_tests PRIVATE TESSA_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
include(GoogleTest)
gtest_discover_tests(tessa_tests DISCOVERY_TIMEOUT 60)

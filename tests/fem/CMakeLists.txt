# test_fem: the finite element solver and the PDE cases (fem/).
file(GLOB ANISOMETRIC_FEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_fem ${ANISOMETRIC_FEM_TESTS})
target_link_libraries(test_fem PRIVATE anisometric_fem doctest::doctest anisometric_warnings)
doctest_discover_tests(test_fem)

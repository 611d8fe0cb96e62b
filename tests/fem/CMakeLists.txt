# test_fem: the finite element solver and the PDE cases (fem/).
file(GLOB ANISOMETRIC_FEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_fem ${ANISOMETRIC_FEM_TESTS})
target_link_libraries(test_fem PRIVATE anisometric_fem doctest::doctest anisometric_warnings)
doctest_discover_tests(test_fem)

# test_fem_adapt: the PDE cases inside the adaptation loop and the study (needs gmsh).
if(TARGET anisometric_adapt)
  file(GLOB ANISOMETRIC_FEM_ADAPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapt/*.cpp)
  add_executable(test_fem_adapt ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${ANISOMETRIC_FEM_ADAPT_TESTS})
  set_target_properties(test_fem_adapt PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(test_fem_adapt PRIVATE anisometric_adapt doctest::doctest anisometric_warnings)
  doctest_discover_tests(test_fem_adapt)
endif()

# test_settings: the run settings (defaults, validation, help), linked with the core only.
file(GLOB ANISOMETRIC_SETTINGS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_settings ${CMAKE_CURRENT_SOURCE_DIR}/../core/main.cpp ${ANISOMETRIC_SETTINGS_TESTS})
target_link_libraries(test_settings PRIVATE anisometric::settings doctest::doctest anisometric_warnings)
doctest_discover_tests(test_settings)

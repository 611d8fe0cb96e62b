# settings: the one home of the run settings of `anisometric adapt`, `anisometric study` and the
# FreeFem plugin: defaults, derived settings, validation of every option value, help strings.
# Depends on the core only, so that the plugin links it without gmsh or VTK.
file(GLOB ANISOMETRIC_SETTINGS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(anisometric_settings STATIC ${ANISOMETRIC_SETTINGS_SOURCES})
add_library(anisometric::settings ALIAS anisometric_settings)
target_include_directories(anisometric_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anisometric_settings PUBLIC anisometric::core fmt::fmt PRIVATE anisometric_warnings)

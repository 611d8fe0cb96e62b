# adapt: the standalone adaptation program on gmsh (BAMG), VTK, cairo. The core stays free of
# all of these; this library glues the core's metrics to a remesher and writes the outputs.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(gmsh_sdk INTERFACE)
target_include_directories(gmsh_sdk SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(gmsh_sdk INTERFACE ${GMSH_LIBRARY})

# The parts, by dependency: remesh (gmsh, ffbamg, the domain), loop (the adaptation loop, the
# optimiser, the test and PDE cases), io (VTK, JSON, PNG, mesh files), app (the commands, CLI11).
set(ANISOMETRIC_ADAPT_PARTS remesh loop io app)
set(ANISOMETRIC_ADAPT_SOURCES)
set(ANISOMETRIC_ADAPT_INCLUDES)
foreach(part ${ANISOMETRIC_ADAPT_PARTS})
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/src/*.cpp)
  list(APPEND ANISOMETRIC_ADAPT_SOURCES ${part_sources})
  list(APPEND ANISOMETRIC_ADAPT_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/${part}/include)
endforeach()
list(REMOVE_ITEM ANISOMETRIC_ADAPT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/app/src/main.cpp)

# Static, so that the interposed gmsh symbol (gmsh_metric_fix.cpp) lands in each executable;
# every executable linking it must export its symbols (anisometric_enable_gmsh_fix below).
add_library(anisometric_adapt STATIC ${ANISOMETRIC_ADAPT_SOURCES})
add_library(anisometric::adapt ALIAS anisometric_adapt)
target_include_directories(anisometric_adapt PUBLIC ${ANISOMETRIC_ADAPT_INCLUDES})
target_link_libraries(anisometric_adapt
  PUBLIC anisometric::core anisometric::settings gmsh_sdk Eigen3::Eigen fmt::fmt
  PRIVATE ${VTK_LIBRARIES} ZLIB::ZLIB PkgConfig::CAIRO CLI11::CLI11 nlohmann_json::nlohmann_json anisometric_warnings)
target_link_libraries(anisometric_adapt PUBLIC anisometric_fem)
target_compile_definitions(anisometric_adapt PRIVATE ANISOMETRIC_VERSION="${PROJECT_VERSION}")
find_program(FFBAMG_EXECUTABLE ffbamg)
if(FFBAMG_EXECUTABLE)
  target_compile_definitions(anisometric_adapt PRIVATE ANISOMETRIC_FFBAMG="${FFBAMG_EXECUTABLE}")
endif()
# -rdynamic: libgmsh's internal calls to intersection(SMetric3, SMetric3) resolve to ours.
set_target_properties(anisometric_adapt PROPERTIES INTERFACE_LINK_OPTIONS "-rdynamic")

add_executable(anisometric app/src/main.cpp)
set_target_properties(anisometric PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(anisometric PRIVATE anisometric_adapt anisometric_warnings)
target_compile_definitions(anisometric PRIVATE
  ANISOMETRIC_VERSION="${PROJECT_VERSION}")

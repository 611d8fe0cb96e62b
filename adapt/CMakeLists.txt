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

# The parts, one static library each, by dependency: app -> loop -> remesh, io -> core.
#   remesh: gmsh's BAMG (with the gmsh < 4.9 fix), FreeFem's ffbamg, the domain;
#   io:     VTK (.vtu/.pvd), PNG pictures (cairo), mesh files in and out, atomic writes;
#   loop:   the adaptation loop, the optimiser, the test and PDE cases, the convergence study;
#   app:    the commands metric, adapt, study, measure (CLI11) and summary.json.
# Static, so that the interposed gmsh symbol (gmsh_metric_fix.cpp) lands in each executable;
# every executable linking them must export its symbols (ENABLE_EXPORTS, -rdynamic below).
function(anisometric_adapt_part part)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/src/*.cpp)
  list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/app/src/main.cpp)
  add_library(anisometric_adapt_${part} STATIC ${sources})
  add_library(anisometric::adapt_${part} ALIAS anisometric_adapt_${part})
  target_include_directories(anisometric_adapt_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${part}/include)
  target_link_libraries(anisometric_adapt_${part} PRIVATE anisometric_warnings)
endfunction()

anisometric_adapt_part(remesh)
target_link_libraries(anisometric_adapt_remesh PUBLIC anisometric::core gmsh_sdk Eigen3::Eigen fmt::fmt)
find_program(FFBAMG_EXECUTABLE ffbamg)
if(FFBAMG_EXECUTABLE)
  target_compile_definitions(anisometric_adapt_remesh PRIVATE ANISOMETRIC_FFBAMG="${FFBAMG_EXECUTABLE}")
endif()
# -rdynamic: libgmsh's internal calls to intersection(SMetric3, SMetric3) resolve to ours.
set_target_properties(anisometric_adapt_remesh PROPERTIES INTERFACE_LINK_OPTIONS "-rdynamic")

anisometric_adapt_part(io)
target_link_libraries(anisometric_adapt_io PUBLIC anisometric::core fmt::fmt
  PRIVATE anisometric_adapt_remesh ${VTK_LIBRARIES} ZLIB::ZLIB PkgConfig::CAIRO)

anisometric_adapt_part(loop)
target_link_libraries(anisometric_adapt_loop PUBLIC anisometric_adapt_remesh anisometric::core anisometric_fem
  anisometric::settings PRIVATE anisometric_adapt_io)

anisometric_adapt_part(app)
target_link_libraries(anisometric_adapt_app PUBLIC anisometric_adapt_loop anisometric_adapt_io
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

# The whole adaptation library (tests, benchmarks, the Python module).
add_library(anisometric_adapt INTERFACE)
add_library(anisometric::adapt ALIAS anisometric_adapt)
target_link_libraries(anisometric_adapt INTERFACE anisometric_adapt_app)

add_executable(anisometric app/src/main.cpp)
set_target_properties(anisometric PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(anisometric PRIVATE anisometric_adapt_app anisometric_warnings)
target_compile_definitions(anisometric PRIVATE
  ANISOMETRIC_VERSION="${PROJECT_VERSION}")

# core: the metric theory. Depends on Eigen, fmt and GiNaC (expression parsing) only;
# never on gmsh, VTK or FreeFem.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
# OpenMP (gcc's libgomp) for the per-vertex and per-element loops; without it they run on one thread.
find_package(OpenMP)

file(GLOB ANISOMETRIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(anisometric_core ${ANISOMETRIC_CORE_SOURCES})
add_library(anisometric::core ALIAS anisometric_core)
if(ANISOMETRIC_FUZZ)
  # No fuzz target reaches the derivative recovery, and clang 14 with UBSan and full debug
  # information takes more than 17 minutes on its fixed-size fits (ASan alone: about a minute).
  set_source_files_properties(src/recovery.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=undefined;-g0")
endif()
target_include_directories(anisometric_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anisometric_core PUBLIC Eigen3::Eigen fmt::fmt PRIVATE PkgConfig::GINAC anisometric_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(anisometric_core PUBLIC OpenMP::OpenMP_CXX)
endif()

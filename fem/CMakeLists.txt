# fem: P1/P2 Lagrange finite element solvers (Poisson, convection-diffusion with SUPG) on
# triangle meshes, and PDE cases with exact solutions. Depends on the core, Eigen and
# SuiteSparse (CHOLMOD for SPD systems, UMFPACK otherwise) only.
find_path(ANISOMETRIC_SUITESPARSE_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(ANISOMETRIC_CHOLMOD_LIB cholmod REQUIRED)
find_library(ANISOMETRIC_UMFPACK_LIB umfpack REQUIRED)
find_library(ANISOMETRIC_SSCONFIG_LIB suitesparseconfig REQUIRED)
find_library(ANISOMETRIC_AMD_LIB amd REQUIRED)

file(GLOB ANISOMETRIC_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(anisometric_fem ${ANISOMETRIC_FEM_SOURCES})
add_library(anisometric::fem ALIAS anisometric_fem)
target_include_directories(anisometric_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(anisometric_fem SYSTEM PRIVATE ${ANISOMETRIC_SUITESPARSE_INCLUDE})
target_link_libraries(anisometric_fem
  PUBLIC anisometric::core Eigen3::Eigen
  PRIVATE ${ANISOMETRIC_UMFPACK_LIB} ${ANISOMETRIC_CHOLMOD_LIB} ${ANISOMETRIC_AMD_LIB}
          ${ANISOMETRIC_SSCONFIG_LIB} anisometric_warnings)

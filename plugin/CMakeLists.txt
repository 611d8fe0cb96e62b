# FreeFem++ plugin AnisoMetric.so: `load "AnisoMetric"` then anisoMetric(Th, u, ...).
# Built against the headers of libfreefem++-dev (Debian: /usr/include/freefem++) with the
# flags `ff-c++ -n` prints (-fPIC -DBAMG_LONG_LONG -DNCHECKPTR); the core is linked in
# statically so the .so only needs FreeFem's own symbols (resolved by FreeFem++ at load).
#
# Use without installing: FF_LOADPATH="<build>/plugin;<MetricPk folder>" FreeFem++ script.edp
# Or `ninja install-freefem-plugin` / `cmake --install . --component freefem-plugin`, which
# copies AnisoMetric.so into ANISOMETRIC_FREEFEM_PLUGIN_DIR (default: the folder holding
# Debian's MetricPk.so, /usr/lib/freefem++).
# MetricPk's parameter names -> ours: plain C++ (no FreeFem), so it is unit-tested anywhere.
add_library(anisometric_plugin_names STATIC metricpk_names.cpp)
target_include_directories(anisometric_plugin_names PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(anisometric_plugin_names PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anisometric_plugin_names PRIVATE anisometric_warnings)

find_path(FREEFEM_INCLUDE_DIR ff++.hpp
  HINTS ENV FREEFEM_INCLUDE_DIR
  PATHS /usr/include/freefem++ /usr/local/include/freefem++ /usr/local/lib/ff++/4.11/include
  PATH_SUFFIXES freefem++)
if(NOT FREEFEM_INCLUDE_DIR)
  message(STATUS "FreeFem++ headers (ff++.hpp) not found: the AnisoMetric plugin is skipped "
                 "(install libfreefem++-dev or set FREEFEM_INCLUDE_DIR)")
  return()
endif()
message(STATUS "FreeFem++ headers: ${FREEFEM_INCLUDE_DIR}")

find_file(FREEFEM_METRICPK MetricPk.so PATHS /usr/lib/freefem++ /usr/local/lib/ff++/4.11/lib
  NO_DEFAULT_PATH)
if(FREEFEM_METRICPK)
  get_filename_component(_ff_plugin_dir ${FREEFEM_METRICPK} DIRECTORY)
else()
  set(_ff_plugin_dir /usr/lib/freefem++)
endif()
set(ANISOMETRIC_FREEFEM_PLUGIN_DIR ${_ff_plugin_dir} CACHE PATH "Where install puts AnisoMetric.so")
set(FREEFEM_PLUGIN_DIR ${_ff_plugin_dir} CACHE INTERNAL "Folder of FreeFem's own plugins (MetricPk.so)")

add_library(AnisoMetric MODULE AnisoMetric.cpp)
set_target_properties(AnisoMetric PROPERTIES PREFIX "" OUTPUT_NAME AnisoMetric SUFFIX ".so"
  POSITION_INDEPENDENT_CODE ON)
# SYSTEM: FreeFem's headers are not warning-clean; our file is.
target_include_directories(AnisoMetric SYSTEM PRIVATE ${FREEFEM_INCLUDE_DIR})
target_compile_definitions(AnisoMetric PRIVATE BAMG_LONG_LONG NCHECKPTR)
# FreeFem's CodeAlloc operator new/delete pair trips a GCC false positive in OneOperatorCode.
target_compile_options(AnisoMetric PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
target_link_libraries(AnisoMetric PRIVATE anisometric_core anisometric_settings anisometric_plugin_names anisometric_warnings)

install(TARGETS AnisoMetric LIBRARY DESTINATION ${ANISOMETRIC_FREEFEM_PLUGIN_DIR}
  COMPONENT freefem-plugin EXCLUDE_FROM_ALL)
add_custom_target(install-freefem-plugin
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --component freefem-plugin
  DEPENDS AnisoMetric
  COMMENT "Installing AnisoMetric.so into ${ANISOMETRIC_FREEFEM_PLUGIN_DIR}")

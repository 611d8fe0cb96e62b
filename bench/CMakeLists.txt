# Benchmarks: programs, not tests. Each bench/core/*.cpp links the core only;
# each bench/adapt/*.cpp links the adaptation library.
file(GLOB ANISOMETRIC_CORE_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
foreach(src ${ANISOMETRIC_CORE_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE anisometric::core anisometric_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # bench_timing.hpp
endforeach()
if(TARGET anisometric_adapt)
  file(GLOB ANISOMETRIC_ADAPT_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapt/*.cpp)
  foreach(src ${ANISOMETRIC_ADAPT_BENCHES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    # -rdynamic: the gmsh < 4.9 rotated-metric fix must interpose libgmsh's symbol
    set_target_properties(${name} PROPERTIES ENABLE_EXPORTS ON)
    target_link_libraries(${name} PRIVATE anisometric_adapt anisometric_warnings)
  endforeach()
endif()

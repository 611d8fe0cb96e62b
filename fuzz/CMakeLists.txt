# Fuzz targets for the mesh readers, the expression parser and the `metric` command.
# With -DANISOMETRIC_FUZZ=ON and clang: libFuzzer executables (fuzz_<name>) and a CTest smoke
# of a few seconds each (label "fuzz"). Otherwise (gcc): replay executables that run each
# target on its seed corpus, under CTest. Commands: fuzz/README.md.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)

set(IO ${PROJECT_SOURCE_DIR}/adapt/io)
set(APP ${PROJECT_SOURCE_DIR}/adapt/app)
add_library(anisometric_fuzz_code STATIC
  ${IO}/src/msh_reader.cpp ${IO}/src/vtu_reader.cpp ${IO}/src/medit_reader.cpp ${IO}/src/mesh_validation.cpp
  ${APP}/src/command_metric.cpp ${APP}/src/command_line.cpp)
target_include_directories(anisometric_fuzz_code PUBLIC ${IO}/include ${APP}/include ${PROJECT_SOURCE_DIR}/adapt/remesh/include)
target_link_libraries(anisometric_fuzz_code PUBLIC anisometric::core anisometric::settings fmt::fmt CLI11::CLI11
                      nlohmann_json::nlohmann_json ZLIB::ZLIB PRIVATE anisometric_warnings)

set(ANISOMETRIC_FUZZ_TARGETS msh vtu medit expression metric)
foreach(name IN LISTS ANISOMETRIC_FUZZ_TARGETS)
  if(ANISOMETRIC_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # seconds, nice'd, on a scratch copy of the corpus so CTest never writes into the sources
    add_test(NAME fuzz_smoke_${name}
             COMMAND sh -c "rm -rf smoke_${name} && cp -r ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} smoke_${name} && \
nice -n 10 $<TARGET_FILE:fuzz_${name}> -max_total_time=5 -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
-max_len=65536 smoke_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # GiNaC/CLN leak a few bytes when an exception leaves them (lsan.supp)
    set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS fuzz
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
    if(ANISOMETRIC_BUILD_TESTS)
      add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
      set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz)
    endif()
  endif()
  target_link_libraries(fuzz_${name} PRIVATE anisometric_fuzz_code anisometric_warnings)
endforeach()

# python: the `anisometric` Python module (pybind11, numpy in and out). Built into
# build/python/anisometric (import with PYTHONPATH=build/python), installed by `cmake --install`
# into the interpreter's dist-packages/site-packages under the install prefix.
file(GLOB ANISOMETRIC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_anisometric MODULE ${ANISOMETRIC_PYTHON_SOURCES})
target_link_libraries(_anisometric PRIVATE anisometric_adapt anisometric_settings anisometric_warnings)
set(ANISOMETRIC_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/anisometric)
set_target_properties(_anisometric PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ANISOMETRIC_PYTHON_PACKAGE_DIR})

# the pure-Python part of the package next to the extension
file(GLOB ANISOMETRIC_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/anisometric/*.py)
foreach(f ${ANISOMETRIC_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${ANISOMETRIC_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

if(NOT DEFINED ANISOMETRIC_PYTHON_INSTALL_DIR)
  # relative to the install prefix; Debian's sysconfig puts /usr/local/ packages in
  # lib/python3.X/dist-packages (scheme posix_local), elsewhere lib/python3.X/site-packages
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
            "import os, sysconfig; r = os.path.relpath(sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'}), '/P'); print(r[6:] if r.startswith('local/') else r)"
    OUTPUT_VARIABLE ANISOMETRIC_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ANISOMETRIC_PYTHON_INSTALL_DIR ${ANISOMETRIC_PYTHON_INSTALL_DIR} CACHE PATH "Install folder of the Python package (relative to the prefix)")
endif()
install(TARGETS _anisometric LIBRARY DESTINATION ${ANISOMETRIC_PYTHON_INSTALL_DIR}/anisometric)
install(FILES ${ANISOMETRIC_PYTHON_FILES} DESTINATION ${ANISOMETRIC_PYTHON_INSTALL_DIR}/anisometric)

if(ANISOMETRIC_BUILD_TESTS)
  set(ANISOMETRIC_PYTHON_ENV
      PYTHONPATH=${CMAKE_BINARY_DIR}/python ANISOMETRIC_EXE=$<TARGET_FILE:anisometric> PYTHONDONTWRITEBYTECODE=1)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${ANISOMETRIC_PYTHON_ENV}" LABELS python)
  # the DOLFINx client at small sizes (skipped, exit 77, when DOLFINx is not installed)
  add_test(NAME python_dolfinx_example
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/dolfinx_poisson.py --ci)
  set_tests_properties(python_dolfinx_example PROPERTIES ENVIRONMENT "${ANISOMETRIC_PYTHON_ENV}" LABELS python
                       SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

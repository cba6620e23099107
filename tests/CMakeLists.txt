# Check unit tests: every tests/c/test_*.c is its own executable and its own ctest test.
# Files named test_*_lapacke.c use LAPACKE as an oracle and are built only with CPOSE_WITH_LAPACKE.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
find_package(Threads REQUIRED)

add_library(cpose_testutil STATIC ${CMAKE_CURRENT_SOURCE_DIR}/c/testutil.c)
target_include_directories(cpose_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/c)
target_link_libraries(cpose_testutil PUBLIC cpose PkgConfig::CHECK Threads::Threads)
target_compile_options(cpose_testutil PRIVATE ${CPOSE_WARNINGS})

file(GLOB CPOSE_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/test_*.c)
foreach(src ${CPOSE_C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "_lapacke$" AND NOT CPOSE_WITH_LAPACKE)
    continue()
  endif()
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${CPOSE_WARNINGS})
  # Tests may reach internal (non-public) headers of the modules they test.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE cpose_testutil)
  if(name MATCHES "_lapacke$")
    target_include_directories(${name} PRIVATE ${LAPACKE_INCLUDE_DIR})
    target_link_libraries(${name} PRIVATE cpose_lapacke ${LAPACKE_LIB} ${OPENBLAS_LIB})
  endif()
  add_test(NAME c_${name} COMMAND ${name})
  set_tests_properties(c_${name} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600;CPOSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

# The portable form of the two-lane gP3P/P3P kernels (-DCPOSE__GP3P_NO_VEC: a struct of two doubles
# instead of the GNU C vector type; what a compiler without vector extensions builds). The gP3P and
# P3P suites run against a core compiled that way (one executable each, core sources included, so
# that no symbol clashes with libcpose), and gp3p_digest must print the same digest of every output
# bit in both forms.
# A test executable with its own copy of the core built in the portable form.
function(cpose_portable_executable name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/c/testutil.c ${CPOSE_SOURCES})
  target_compile_definitions(${name} PRIVATE CPOSE__GP3P_NO_VEC)
  target_compile_options(${name} PRIVATE ${CPOSE_WARNINGS} -fno-math-errno)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
                             ${CMAKE_CURRENT_SOURCE_DIR}/c)
  target_link_libraries(${name} PRIVATE PkgConfig::CHECK Threads::Threads ${CPOSE_LIBM})
endfunction()
foreach(name test_gp3p test_p3p)
  cpose_portable_executable(portable_${name} ${CMAKE_CURRENT_SOURCE_DIR}/c/${name}.c)
  add_test(NAME c_portable_${name} COMMAND portable_${name})
  set_tests_properties(c_portable_${name} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600;CPOSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
add_executable(gp3p_digest ${CMAKE_CURRENT_SOURCE_DIR}/c/gp3p_digest.c)
target_compile_options(gp3p_digest PRIVATE ${CPOSE_WARNINGS})
target_link_libraries(gp3p_digest PRIVATE cpose_testutil)
cpose_portable_executable(gp3p_digest_portable ${CMAKE_CURRENT_SOURCE_DIR}/c/gp3p_digest.c)
add_test(NAME gp3p_portable_identical
  COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:gp3p_digest> -DB=$<TARGET_FILE:gp3p_digest_portable>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)

# Symbol check: the core objects reference no heap allocator and no I/O.
add_test(NAME core_symbols
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:cpose> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)

# Consumer project built against the installed tree, with find_package and with pkg-config.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}
          -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

if(CPOSE_BUILD_PYTHON)
  if(NOT CPOSE_PYTHON)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(CPOSE_PYTHON ${Python3_EXECUTABLE})
  endif()
  add_test(NAME pytest COMMAND ${CPOSE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    ENVIRONMENT "CPOSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # Generated sources must equal what the generators produce now.
  add_test(NAME codegen_up_to_date COMMAND ${CPOSE_PYTHON} ${PROJECT_SOURCE_DIR}/tools/codegen/check_generated.py)
  set_tests_properties(codegen_up_to_date PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

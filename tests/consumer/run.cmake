# Install the build tree into a private prefix, then build the consumer two ways:
# CMake find_package(cpose CONFIG) and pkg-config. Both executables must run and pass.
set(PREFIX ${BIN}/_consumer/install)
file(REMOVE_RECURSE ${BIN}/_consumer)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BIN} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed")
endif()

# 1. find_package
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER} -B ${BIN}/_consumer/cmake
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN}/_consumer/cmake RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${BIN}/_consumer/cmake/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "find_package consumer failed with ${rc}")
endif()
message(STATUS "find_package: ${out}")

# 2. pkg-config (shared library found at run time through an rpath to the private prefix)
find_program(PKGCONF pkg-config REQUIRED)
find_program(CC_EXE NAMES cc gcc clang REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/lib/pkgconfig:${PREFIX}/lib64/pkgconfig:${PREFIX}/lib/x86_64-linux-gnu/pkgconfig)
execute_process(COMMAND ${PKGCONF} --cflags cpose OUTPUT_VARIABLE cflags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc1)
execute_process(COMMAND ${PKGCONF} --libs cpose OUTPUT_VARIABLE libs OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc2)
execute_process(COMMAND ${PKGCONF} --variable=libdir cpose OUTPUT_VARIABLE libdir OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "pkg-config cannot find cpose")
endif()
separate_arguments(cflags UNIX_COMMAND "${cflags}")
separate_arguments(libs UNIX_COMMAND "${libs}")
execute_process(COMMAND ${CC_EXE} -std=c99 -Wall -Werror ${cflags} ${CONSUMER}/main.c -o ${BIN}/_consumer/pc_consumer
                        ${libs} -lm -Wl,-rpath,${libdir}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config consumer build failed:\n${err}")
endif()
execute_process(COMMAND ${BIN}/_consumer/pc_consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config consumer failed with ${rc}")
endif()
message(STATUS "pkg-config: ${out}")

cmake_minimum_required(VERSION 3.16)
project(cpose VERSION 0.1.0 LANGUAGES C)

# Top-level build: tests on by default; as a subproject: off.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CPOSE_TOPLEVEL ON)
else()
  set(CPOSE_TOPLEVEL OFF)
endif()
option(CPOSE_BUILD_TESTS "Build the Check unit tests and register pytest with ctest" ${CPOSE_TOPLEVEL})
option(CPOSE_WITH_LAPACKE "Use LAPACKE/OpenBLAS as test oracle and optional backend" OFF)
option(CPOSE_BUILD_PYTHON "Register the Python (cffi) tests with ctest" OFF)
option(CPOSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CPOSE_BUILD_TOOLS "Build tools/demo and tools/bench C programs" ${CPOSE_TOPLEVEL})

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CPOSE_WARNINGS -Wall -Wextra -Wpedantic -Werror)

if(CPOSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

# ---- the core: libm only -------------------------------------------------
file(GLOB CPOSE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*/*.c)
list(FILTER CPOSE_SOURCES EXCLUDE REGEX "/src/lapacke/")  # optional backend: its own library below
file(GLOB CPOSE_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/cpose/*.h)

# One object library, two archives: static and shared share the compiled objects (PIC).
add_library(cpose_objects OBJECT ${CPOSE_SOURCES})
set_target_properties(cpose_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The core never reads errno, so libm calls such as sqrt may compile to single instructions.
target_compile_options(cpose_objects PRIVATE ${CPOSE_WARNINGS} -fno-math-errno)
target_include_directories(cpose_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)

find_library(CPOSE_LIBM m)

add_library(cpose STATIC $<TARGET_OBJECTS:cpose_objects>)
add_library(cpose_shared SHARED $<TARGET_OBJECTS:cpose_objects>)
set_target_properties(cpose_shared PROPERTIES OUTPUT_NAME cpose
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(t cpose cpose_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(CPOSE_LIBM)
    target_link_libraries(${t} PUBLIC ${CPOSE_LIBM})
  endif()
endforeach()
add_library(cpose::cpose ALIAS cpose)
add_library(cpose::cpose_shared ALIAS cpose_shared)

# ---- optional LAPACKE backend / oracle -----------------------------------
if(CPOSE_WITH_LAPACKE)
  find_path(LAPACKE_INCLUDE_DIR lapacke.h REQUIRED)
  find_library(LAPACKE_LIB lapacke REQUIRED)
  find_library(OPENBLAS_LIB openblas REQUIRED)
  # The backend lives in its own library so the core never depends on LAPACK.
  file(GLOB CPOSE_LAPACKE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/lapacke/*.c)
  if(CPOSE_LAPACKE_SOURCES)
    add_library(cpose_lapacke STATIC ${CPOSE_LAPACKE_SOURCES})
    target_compile_options(cpose_lapacke PRIVATE ${CPOSE_WARNINGS})
    target_include_directories(cpose_lapacke PUBLIC ${LAPACKE_INCLUDE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(cpose_lapacke PUBLIC cpose ${LAPACKE_LIB} ${OPENBLAS_LIB})
    target_include_directories(cpose_lapacke PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
    install(TARGETS cpose_lapacke ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endif()

# ---- install + exported package + pkg-config -------------------------------
install(TARGETS cpose cpose_shared EXPORT cposeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CPOSE_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cpose)
install(EXPORT cposeTargets NAMESPACE cpose:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cpose)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cposeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cposeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cpose)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cposeConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cposeConfig.cmake ${PROJECT_BINARY_DIR}/cposeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cpose)
# Relocatable .pc: the prefix is derived from the file's own location, so `cmake --install --prefix`
# to any directory gives a working pkg-config file.
file(RELATIVE_PATH CPOSE_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(${PROJECT_SOURCE_DIR}/cmake/cpose.pc.in ${PROJECT_BINARY_DIR}/cpose.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cpose.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- tools -------------------------------------------------------------------
if(CPOSE_BUILD_TOOLS)
  file(GLOB CPOSE_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/demo/*.c ${PROJECT_SOURCE_DIR}/tools/bench/*.c)
  foreach(src ${CPOSE_TOOL_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${CPOSE_WARNINGS})
    target_link_libraries(${name} PRIVATE cpose)
  endforeach()
endif()

# ---- tests -------------------------------------------------------------------
if(CPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

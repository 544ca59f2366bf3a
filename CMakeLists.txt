cmake_minimum_required(VERSION 3.25)
project(semap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(SEMAP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SEMAP_BUILD_TESTS "Build the test suite" ON)
option(SEMAP_BUILD_BENCH "Build the benchmarks" ON)

# Warnings as errors apply to our own targets only (generated protobuf code is exempt).
set(SEMAP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror)
function(semap_warnings target)
  target_compile_options(${target} PRIVATE ${SEMAP_WARNINGS})
endfunction()

if(SEMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)

# The real sensor data of ../shared/data (see its SOURCES.md). A clone elsewhere finds it
# through $SEMAP_DATA_DIR or the workplace's fixed location; without it the real-data tests
# fail, saying where they looked, and `semap-eval localisation` needs --data.
set(SEMAP_DATA_DIR "")
foreach(candidate "$ENV{SEMAP_DATA_DIR}" "${PROJECT_SOURCE_DIR}/../shared/data" "/work/shared/data")
  if(candidate AND EXISTS "${candidate}/SOURCES.md")
    set(SEMAP_DATA_DIR "${candidate}")
    break()
  endif()
endforeach()
if(NOT SEMAP_DATA_DIR)
  message(WARNING "shared/data not found ($SEMAP_DATA_DIR, ../shared/data, /work/shared/data): real-data tests will fail")
  set(SEMAP_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data")
endif()

add_subdirectory(proto)
add_subdirectory(core)
add_subdirectory(storage)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(robot-agent)
add_subdirectory(eval)

if(SEMAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SEMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ARL: Active Reward Learning (Daniel et al., RSS 2014) as a distributed system over Fast DDS.
cmake_minimum_required(VERSION 3.22)
project(arl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ARL_WERROR "Treat warnings as errors in ARL's own code" ON)
option(ARL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ARL_BUILD_BENCH "Build the Google Benchmark suites" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(NLopt REQUIRED CONFIG
             HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(Protobuf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian builds it as a library
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings apply to ARL's own targets only; generated code is compiled without -Werror.
function(arl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ARL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(sim)
add_subdirectory(hardware)
add_subdirectory(clients)

if(ARL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ARL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.25)
project(StrapdownStudio VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "IMU monitoring, calibration and strapdown navigation for test carts")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRAPDOWN_BUILD_GUI "Build the Qt GUI and the Qt-based parts of core" ON)
option(STRAPDOWN_BUILD_TESTS "Build the tests" ON)
option(STRAPDOWN_BUILD_BENCH "Build the benchmarks" ON)
option(STRAPDOWN_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(StrapdownWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(STRAPDOWN_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts SerialPort Svg Test)
  set(CMAKE_AUTOMOC ON)
endif()

add_subdirectory(core)
if(STRAPDOWN_BUILD_GUI)
  add_subdirectory(report)  # before app: the CLI links strapdown_report when it exists
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(STRAPDOWN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRAPDOWN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STRAPDOWN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

include(packaging/CPackConfig.cmake OPTIONAL)

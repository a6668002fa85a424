# vergence: an active stereo camera head server (core library, server, tests, benchmarks).
cmake_minimum_required(VERSION 3.25)
project(vergence VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VERGENCE_WERROR "Treat warnings as errors (CI)" OFF)
option(VERGENCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VERGENCE_BUILD_TESTS "Build the tests" ON)
option(VERGENCE_BUILD_BENCH "Build the benchmarks" ON)
option(VERGENCE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# A compiler cache when the machine has one (developers' machines; CI builds without).
find_program(VERGENCE_CCACHE ccache)
if(VERGENCE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VERGENCE_CCACHE})
endif()
if(VERGENCE_WERROR)
  add_compile_options(-Werror)
endif()
if(VERGENCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Only the OpenCV modules the server runs: each one's runtime package is a dependency of the
# container image (imgcodecs alone pulls GDAL, FFmpeg and ~170 packages; stills are read with
# libpng and TurboJPEG instead, rig/image_file.hpp).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio objdetect calib3d)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)

# Where the cascades live on Debian (opencv-data); compiled in as the default.
set(VERGENCE_CASCADE_DIR "/usr/share/opencv4/haarcascades" CACHE PATH "Haar cascade folder")
set(VERGENCE_WEB_DIR "${CMAKE_INSTALL_PREFIX}/share/vergence/web" CACHE PATH "Installed dashboard folder")

# The core: every area under server/<area>/ except main.cpp. Globbed so that adding a
# file to an area needs no edit here; the folders themselves are the architecture.
file(GLOB_RECURSE VERGENCE_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/server/*/*.cpp)
list(FILTER VERGENCE_CORE_SOURCES EXCLUDE REGEX "/server/tools/")
add_library(vergence_core STATIC ${VERGENCE_CORE_SOURCES})
# The paths above, as a generated header rather than compile definitions: only the files that
# include it depend on where the checkout is.
configure_file(cmake/build_paths.hpp.in ${CMAKE_BINARY_DIR}/generated/vergence/build_paths.hpp @ONLY)
target_include_directories(vergence_core PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(vergence_core PUBLIC
  ${OpenCV_LIBS} nlohmann_json::nlohmann_json PkgConfig::HTTPLIB PkgConfig::TURBOJPEG PkgConfig::PNG
  PkgConfig::MOSQUITTO
  Threads::Threads util)

add_executable(vergence-server server/main.cpp)
target_link_libraries(vergence-server PRIVATE vergence_core)

# Small programs beside the server (the simulated Maestro on a pty, ...): tools/<name>.cpp.
file(GLOB VERGENCE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/tools/*.cpp)
foreach(tool_source ${VERGENCE_TOOL_SOURCES})
  get_filename_component(tool_name ${tool_source} NAME_WE)
  string(REPLACE "_" "-" tool_name ${tool_name})
  add_executable(${tool_name} ${tool_source})
  target_link_libraries(${tool_name} PRIVATE vergence_core)
  install(TARGETS ${tool_name} RUNTIME DESTINATION bin)
endforeach()

install(TARGETS vergence-server RUNTIME DESTINATION bin)
install(DIRECTORY web/ DESTINATION share/vergence/web)
install(DIRECTORY config/ DESTINATION share/vergence/config)

if(VERGENCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VERGENCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

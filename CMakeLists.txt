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
# OpenCV's videoio reads the cameras given as rtsp://, https:// or a video file (FFmpeg,
# GStreamer: ~178 Debian packages, ~314 MB in the image). V4L2 devices and http:// MJPEG are
# read without it, so the lean container image builds with OFF; a camera that needs it is then
# refused at start (rig/videoio_support.hpp).
option(VERGENCE_WITH_VIDEOIO "Read rtsp://, https:// and video-file cameras with OpenCV's videoio" ON)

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
# libpng and TurboJPEG instead, rig/image_file.hpp). OpenCV_LIBS lists just these.
set(VERGENCE_OPENCV_MODULES core imgproc objdetect calib3d)
if(VERGENCE_WITH_VIDEOIO)
  list(APPEND VERGENCE_OPENCV_MODULES videoio)
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS ${VERGENCE_OPENCV_MODULES})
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
# With videoio or without: the OpenCV reader and its factory, or a factory that refuses.
if(VERGENCE_WITH_VIDEOIO)
  list(FILTER VERGENCE_CORE_SOURCES EXCLUDE REGEX "/server/rig/videoio_absent\\.cpp$")
else()
  list(FILTER VERGENCE_CORE_SOURCES EXCLUDE REGEX "/server/rig/(opencv_camera|videoio_present)\\.cpp$")
endif()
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
  if(NOT VERGENCE_WITH_VIDEOIO)
    # The suite reads video files as cameras and tests the OpenCV reader itself.
    message(FATAL_ERROR "the tests need VERGENCE_WITH_VIDEOIO=ON; a build without videoio "
                        "(the lean image's) is configured with -DVERGENCE_BUILD_TESTS=OFF")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()
if(VERGENCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

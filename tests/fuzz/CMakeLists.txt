# The fuzz targets (issue 10), one per input kind: fuzz_<target>.cpp defines
# LLVMFuzzerTestOneInput, tests/fuzz/corpus/<target>/ holds its seeds and every crash found.
# Always: a regression driver per target, linked with the core, that replays its corpus once as a
# ctest test (gcc needs no libFuzzer). With VERGENCE_FUZZ and clang: the libFuzzer executables
# (scripts/fuzz.sh), built from only the server sources the targets call, not the whole core;
# fuzz_routes alone drives the whole server, so in that build the core itself is instrumented.
set(VERGENCE_FUZZ_TARGETS maestro_reply config json_body router_path stream_query routes)
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

foreach(target ${VERGENCE_FUZZ_TARGETS})
  add_executable(fuzz_${target}_regression fuzz_${target}.cpp regression_main.cpp)
  target_link_libraries(fuzz_${target}_regression PRIVATE vergence_core)
  add_test(NAME fuzz_regression_${target} COMMAND fuzz_${target}_regression ${fuzz_corpus}/${target})
  set_tests_properties(fuzz_regression_${target} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()

if(VERGENCE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VERGENCE_FUZZ needs clang (libFuzzer): CXX=clang++-14, see scripts/fuzz.sh")
  endif()
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # The server sources the targets call, instrumented; a static library, so each target links
  # only the objects it uses.
  set(fuzz_server_sources
    maestro/protocol.cpp maestro/command_decoder.cpp maestro/error_bits.cpp
    config/config.cpp config/config_loader.cpp config/json_reader.cpp config/access_token.cpp
    config/mqtt_config.cpp
    api/http_json.cpp api/look_request.cpp api/stream_request.cpp api/router.cpp api/handler_guard.cpp
    api/request_counters.cpp
    hub/stream_options.cpp
    log/log.cpp)
  list(TRANSFORM fuzz_server_sources PREPEND ${CMAKE_SOURCE_DIR}/server/)
  add_library(vergence_fuzz_server STATIC EXCLUDE_FROM_ALL ${fuzz_server_sources})
  target_include_directories(vergence_fuzz_server PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/server/config)
  target_link_libraries(vergence_fuzz_server PUBLIC
    nlohmann_json::nlohmann_json PkgConfig::HTTPLIB opencv_core Threads::Threads)
  target_compile_options(vergence_fuzz_server PUBLIC
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_include_directories(vergence_fuzz_server SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

  # The whole core for fuzz_routes, instrumented like the sources above; line tables only and
  # -O1, which is what the sanitizers' reports need, so that its 160 files build in fewer minutes.
  target_compile_options(vergence_core PRIVATE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    -O1 -gline-tables-only)

  add_custom_target(fuzz_targets)
  foreach(target ${VERGENCE_FUZZ_TARGETS})
    add_executable(fuzz_${target} EXCLUDE_FROM_ALL fuzz_${target}.cpp)
    if(target STREQUAL "routes")
      target_link_libraries(fuzz_${target} PRIVATE vergence_core)
      target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                             -fno-sanitize-recover=all -fno-omit-frame-pointer)
    else()
      target_link_libraries(fuzz_${target} PRIVATE vergence_fuzz_server)
    endif()
    target_link_options(fuzz_${target} PRIVATE ${fuzz_flags})
    add_dependencies(fuzz_targets fuzz_${target})
  endforeach()
  # look_request.cpp also applies a look to the loop, which this build does not have.
  target_sources(fuzz_json_body PRIVATE loop_stubs.cpp)
endif()

# Three tiers of GoogleTest executables (unit: pure; component: simulated hardware and ptys;
# api: a server on an ephemeral loopback port), plus the browser test driven by node.
find_package(GTest REQUIRED)
# The tests decode what the server sends with OpenCV's own codecs (an independent decoder) and
# read streams with its FFmpeg backend; the server itself links neither.
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs videoio)
include(GoogleTest)

foreach(tier unit component api)
  file(GLOB tier_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*.cpp)
  if(tier_sources)
    add_executable(${tier}_tests ${tier_sources})
    target_link_libraries(${tier}_tests PRIVATE vergence_core ${OpenCV_LIBS} GTest::gtest_main GTest::gmock)
    target_include_directories(${tier}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # Line tables only in the optimised tests (file and line in a backtrace, no local variables):
    # a test file then compiles in about 70 % of the time (8.1 -> 6.0 s, 13.0 -> 9.3 s measured),
    # and the tests are a third of the files `make test` compiles.
    target_compile_options(${tier}_tests PRIVATE $<$<CONFIG:RelWithDebInfo>:-g1>)
    gtest_discover_tests(${tier}_tests
      PROPERTIES LABELS ${tier}
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Stream readers and the browser, against the real server binary.
file(GLOB script_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*_test.sh)
foreach(script ${script_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:vergence-server> ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS api TIMEOUT 300)
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/browser/dashboard.test.mjs)
  add_test(NAME browser_dashboard
    COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser/dashboard.test.mjs
            $<TARGET_FILE:vergence-server> ${CMAKE_BINARY_DIR})
  set_tests_properties(browser_dashboard PROPERTIES LABELS browser TIMEOUT 300)
endif()
add_subdirectory(deploy)
add_subdirectory(fuzz)

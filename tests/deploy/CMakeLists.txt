# Deployment tests (docker/, config/container*.json): no Docker engine needed. Python's
# unittest modules, run by run.py; the staged-root test installs the build into a DESTDIR.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  # `make run` configures before the test packages (python3 among them) are installed; a test
  # run without them must fail, not pass with the deploy tier missing.
  message(WARNING "python3 not found: the deploy tests cannot run (scripts/install-deps.sh installs it)")
  add_test(NAME deploy_needs_python3 COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(deploy_needs_python3 PROPERTIES LABELS deploy)
  return()
endif()

set(deploy_runner ${CMAKE_CURRENT_SOURCE_DIR}/run.py)
foreach(module test_udev_rule test_compose test_dockerfile test_makefile)
  string(REPLACE "test_" "deploy_" name ${module})
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${deploy_runner} ${module})
endforeach()
add_test(NAME deploy_systemd_unit
  COMMAND ${Python3_EXECUTABLE} ${deploy_runner} test_systemd_unit $<TARGET_FILE:vergence-server>)
add_test(NAME deploy_staged_root
  COMMAND ${Python3_EXECUTABLE} ${deploy_runner} test_staged_root
          $<TARGET_FILE:vergence-server> ${CMAKE_BINARY_DIR})
set_tests_properties(deploy_udev_rule deploy_compose deploy_dockerfile deploy_makefile deploy_systemd_unit
                     deploy_staged_root
  PROPERTIES LABELS deploy TIMEOUT 180 SKIP_RETURN_CODE 77)

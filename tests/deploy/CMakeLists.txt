# Deployment tests (docker/, config/container*.json): no Docker engine needed. Python's
# unittest modules, run by run.py; the staged-root test installs the build into a DESTDIR.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(deploy_runner ${CMAKE_CURRENT_SOURCE_DIR}/run.py)
foreach(module test_udev_rule test_compose test_dockerfile)
  string(REPLACE "test_" "deploy_" name ${module})
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${deploy_runner} ${module})
endforeach()
add_test(NAME deploy_systemd_unit
  COMMAND ${Python3_EXECUTABLE} ${deploy_runner} test_systemd_unit $<TARGET_FILE:vergence-server>)
add_test(NAME deploy_staged_root
  COMMAND ${Python3_EXECUTABLE} ${deploy_runner} test_staged_root
          $<TARGET_FILE:vergence-server> ${CMAKE_BINARY_DIR})
set_tests_properties(deploy_udev_rule deploy_compose deploy_dockerfile deploy_systemd_unit
                     deploy_staged_root
  PROPERTIES LABELS deploy TIMEOUT 180 SKIP_RETURN_CODE 77)

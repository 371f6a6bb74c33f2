# hapnav as an installed package (cmake --install, examples/embed, the installed command line).
# Release stage only: an asan build's libraries need the sanitizer runtime in every consumer.
set(cases
  embed_program_builds_and_feels_the_label
  installed_hapnav_draws_with_its_own_script
  moved_hapnav_implies_no_plot)
foreach(case ${cases})
  add_test(NAME install.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(install.${case} PROPERTIES LABELS "install;asan_skip" TIMEOUT 600)
endforeach()

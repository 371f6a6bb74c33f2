# Command-line tests: each case of curve_cli_test.py is one ctest test.
set(cases
  default_run_writes_all_outputs
  same_run_gives_same_bytes
  help_documents_flags
  bad_flags_exit_2_and_write_nothing
  unwritable_out_dir_exits_2
  analytic_and_voxel_regions_run)
foreach(case ${cases})
  add_test(NAME cli.curve.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/curve_cli_test.py $<TARGET_FILE:hapnav> ${case})
  set_tests_properties(cli.curve.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

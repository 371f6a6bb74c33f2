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

# make-anatomy: deterministic, and the committed models/anatomy files are what it writes.
add_test(NAME cli.make_anatomy.matches_committed_models
         COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_anatomy_cli_test.py $<TARGET_FILE:hapnav>
                 ${PROJECT_SOURCE_DIR}/models/anatomy)
set_tests_properties(cli.make_anatomy.matches_committed_models PROPERTIES LABELS cli TIMEOUT 300)

# check: every bundled scenario validates; a broken copy exits 2 naming file, line and key.
add_test(NAME cli.check.bundled_and_broken_scenarios
         COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_test.py $<TARGET_FILE:hapnav>
                 ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(cli.check.bundled_and_broken_scenarios PROPERTIES LABELS cli TIMEOUT 300)

# run and compare: outputs, default folder, bad scenarios, determinism.
set(run_cases run_writes_its_files compare_writes_its_files default_out_dir_is_the_scenarios
    bad_scenario_exits_2_and_writes_nothing same_bytes_twice timings_change_no_output build_threads_change_no_output)
foreach(case ${run_cases})
  add_test(NAME cli.run.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios ${case})
  set_tests_properties(cli.run.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

# run and compare on scenarios over the real files of ../shared/data/real (skipped without them).
foreach(name kuka_kidney arm_brain1)
  add_test(NAME cli.real.${name}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/real_data_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/tests/data/real_scenarios/${name}.yaml ${PROJECT_SOURCE_DIR}/../shared/data/real)
  set_tests_properties(cli.real.${name} PROPERTIES LABELS cli TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()

# scripts/plot_study.py: the study's figures from a tiny per-trial CSV, and exit 2 on bad input.
set(plot_study_cases writes_both_figures several_models_same_bytes_twice help_documents_outputs
    missing_file_exits_2 malformed_csv_exits_2)
foreach(case ${plot_study_cases})
  add_test(NAME cli.plot_study.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_study_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/plot_study.py ${case})
  # Python only (no hapnav code runs): nothing for the sanitizers to check.
  set_tests_properties(cli.plot_study.${case} PROPERTIES LABELS "cli;asan_skip" TIMEOUT 300)
endforeach()

# study: outputs, the same bytes on one or two threads, --help, bad study files.
set(study_cases study_writes_its_files same_bytes_twice help_documents_flags bad_input_exits_2_and_writes_nothing)
foreach(case ${study_cases})
  add_test(NAME cli.study.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios/studies ${case})
  set_tests_properties(cli.study.${case} PROPERTIES LABELS cli TIMEOUT 900)
endforeach()

# snapshot, click, label and the clicks of a scenario run: outputs, determinism, bad input.
set(perception_cases snapshot_writes_its_files snapshot_same_bytes_twice snapshot_marked_preview_follows_the_scenario
    click_names_the_nerve click_bad_input_exits_2 label_any_image label_bad_input_exits_2 run_reports_its_clicks
    bad_clicks_exit_2 help_documents_flags)
foreach(case ${perception_cases})
  add_test(NAME cli.perception.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/perception_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios ${case})
  set_tests_properties(cli.perception.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

# run: unfelt contacts warned (cube26 misses the shaft on the trigeminal nerve), and no warning
# with 128 Fibonacci satellites.
foreach(case unfelt_contacts_warn dense_layout_no_unfelt_warning)
  add_test(NAME cli.run.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios ${case})
  set_tests_properties(cli.run.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

# study: a support model with unfelt contact ticks (cube26 on the shaft world) is warned about.
add_test(NAME cli.study.unfelt_contacts_warn
         COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study_cli_test.py $<TARGET_FILE:hapnav>
                 ${PROJECT_SOURCE_DIR}/scenarios/studies unfelt_contacts_warn)
set_tests_properties(cli.study.unfelt_contacts_warn PROPERTIES LABELS cli TIMEOUT 900)

# Run-twice determinism checks: the asan stage runs each command once in the cases above, so the
# second, identical run adds nothing for the sanitizers (docs/testing.md).
set_tests_properties(cli.run.same_bytes_twice cli.study.same_bytes_twice cli.curve.same_run_gives_same_bytes
                     cli.perception.snapshot_same_bytes_twice PROPERTIES LABELS "cli;asan_skip")
# The longest command-line tests start first (see HAPNAV_LONG_TESTS in tests/CMakeLists.txt).
set_tests_properties(cli.plot_study.malformed_csv_exits_2 PROPERTIES COST 45)
set_tests_properties(cli.study.same_bytes_twice PROPERTIES COST 30)

# serve: the live loop with the reference device client over loopback (recording, forces, latency,
# watchdog, malformed datagrams), SIGINT, --help and bad input. The round trips measure real time:
# the asan stage, several times slower, leaves them out (docs/testing.md).
set(serve_cases loopback_round_trip sigint_writes_the_recording replay_reproduces_the_tool_path
    starts_with_latency_and_passivity bad_input_exits_2_and_writes_nothing
    help_documents_flags)
foreach(case ${serve_cases})
  add_test(NAME cli.serve.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/serve_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/scripts/device_client.py ${case})
  set_tests_properties(cli.serve.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
set_tests_properties(cli.serve.loopback_round_trip cli.serve.sigint_writes_the_recording cli.serve.replay_reproduces_the_tool_path
                     cli.serve.starts_with_latency_and_passivity PROPERTIES LABELS "cli;asan_skip")

# live: the window under Xvfb (xvfb-run from scripts/setup.sh; no display needed), driven by
# scripts: the nerve's region tinted after a click on its pixel, the force arrow once the tool is
# near the marked nerve, the docs' demo script, the reference network device moving the tool, the
# layout, margin, profile, latency and passivity changed while running, and bad input (scripts, flags, a display that
# cannot open) exiting 2. Mesa's and X11's own allocations under a window are not hapnav's: the
# asan stage leaves the window's cases out (docs/testing.md).
find_program(HAPNAV_XVFB_RUN xvfb-run REQUIRED)
set(live_cases click_tints_the_nerve force_arrow_near_the_marked_nerve docs_demo_plays network_device_moves_the_tool
    replay_plays_a_recorded_hand parameters_change_while_running
    bad_input_exits_2 help_documents_flags)
foreach(case ${live_cases})
  add_test(NAME cli.live.${case}
           COMMAND ${HAPNAV_XVFB_RUN} -a -s "-screen 0 1920x1080x24"
                   ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/live_cli_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/docs ${PROJECT_SOURCE_DIR}/scripts/device_client.py
                   ${case})
  set_tests_properties(cli.live.${case} PROPERTIES LABELS "cli;asan_skip" TIMEOUT 300)
endforeach()
set_tests_properties(cli.live.help_documents_flags PROPERTIES LABELS cli)
# The 3D view renders on a SCHED_IDLE thread, which runs only on a core nothing else wants: the
# cases that check it run alone (under ctest -j2 another test's loop would take its core).
set_tests_properties(cli.live.force_arrow_near_the_marked_nerve cli.live.docs_demo_plays PROPERTIES RUN_SERIAL TRUE)

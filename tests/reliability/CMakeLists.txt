# Hostile inputs (issue 13): each case generates one bad input and runs every command that reads
# it; each must exit 2 with the same one-line message and leave previous outputs as they were.
set(hostile_cases
    corrupt_mesh corrupt_volume mesh_link_loop mesh_is_a_directory volume_is_a_fifo label_table_is_a_fifo
    scenario_is_a_fifo label_image_is_a_fifo duplicate_section rate_999 stiffness_1e12 duration_1e300 tool_radius_1e300
    unknown_tool_link untouchable_label_in_the_wrong_case untouchable_label_ambiguous_by_case label_without_voxels mesh_in_the_wrong_unit
    deep_urdf_chain two_meshes_one_label output_dir_is_a_file)
foreach(case ${hostile_cases})
  add_test(NAME reliability.hostile.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(reliability.hostile.${case} PROPERTIES LABELS reliability TIMEOUT 900)
endforeach()

# Nothing lost (issue 13): signals during the run, the writing and the plot leave the previous
# output whole; a failed plot or --no-plot leaves no old plot beside new tables; a label with a comma
# and a line break in ticks.csv; the device's largest force and faults in a study's tables.
set(nothing_lost_cases
    sigint_during_run sigint_while_writing signal_during_plot failed_plot no_plot_leaves_no_old_plot
    label_with_comma_and_newline device_limit_hit)
foreach(case ${nothing_lost_cases})
  add_test(NAME reliability.nothing_lost.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nothing_lost_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(reliability.nothing_lost.${case} PROPERTIES LABELS reliability TIMEOUT 900)
endforeach()
# Under the sanitizers one signal case stands for the rest: each of the others runs a whole
# scenario two or three times (40-120 s each under ASan) to check which files survive, which the
# release stage checks; the staging and signal code they reach is the same.
set_tests_properties(reliability.nothing_lost.sigint_while_writing reliability.nothing_lost.signal_during_plot
                     reliability.nothing_lost.failed_plot reliability.nothing_lost.no_plot_leaves_no_old_plot
                     reliability.nothing_lost.device_limit_hit reliability.nothing_lost.label_with_comma_and_newline
                     PROPERTIES LABELS "reliability;asan_skip")

# Real formats (issue 13): layered 3D Slicer segmentations, URDF inertias rounded in the file and
# `check --json`; the real_* cases read ../shared/data/real and skip (77) without it.
set(real_format_cases
    misspelled_segment_name segment_name_in_another_case inertia_breaks_triangle_by_10_percent inertia_rounded_in_the_file
    layered_segmentation_by_name check_json_against_files check_json_mimic_dof real_brain1_check_json real_kuka_check_json)
foreach(case ${real_format_cases})
  add_test(NAME reliability.formats.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/real_formats_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case} ${PROJECT_SOURCE_DIR}/../shared/data/real)
  set_tests_properties(reliability.formats.${case} PROPERTIES LABELS reliability TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()

# Limits that hold (issue 13): small inputs that ask for more memory than the budget, and images
# given as label maps; each case runs under a 2 GiB address-space limit and must exit 2 with one line.
set(limits_cases
    nrrd_claims_17_gb gzip_nrrd_claims_gigabytes float_ct_volume int16_ct_volume labels_300000
    long_run_streams_its_table satellites_2e9 rings_1e5_by_1e5 camera_view_16384_squared mesh_in_mm_without_scale
    png_30000_squared
    curve_1e12_samples setup_progress_on_a_terminal)
# Sanitized builds cannot run under an address-space limit; the test bounds each allocation instead.
set(limits_flags "")
if(HAPNAV_SANITIZE)
  set(limits_flags --sanitized)
endif()
foreach(case ${limits_cases})
  add_test(NAME reliability.limits.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/limits_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case} ${limits_flags})
  set_tests_properties(reliability.limits.${case} PROPERTIES LABELS reliability TIMEOUT 900)
endforeach()

# Peak resident memory says nothing under ASan, whose quarantine keeps freed memory (up to 256 MB)
# out of reuse: the streamed run's RSS grows there with what it allocated, not with what it holds.
set_tests_properties(reliability.limits.long_run_streams_its_table PROPERTIES LABELS "reliability;asan_skip")

# Nothing silent (issue 13): unreachable waypoints (check and run agree; run warns, --strict exits
# 3), study parameters outside their physical ranges, a study whose trials reach no target.
set(nothing_silent_cases
    unreachable_first_waypoint unreachable_first_waypoint_orientation unreachable_later_waypoint
    study_packet_loss_1 study_latency_10s study_motion_scale_1e6 study_operators_2000 study_unreachable_start
    study_reaching_no_target)
foreach(case ${nothing_silent_cases})
  add_test(NAME reliability.nothing_silent.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nothing_silent_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(reliability.nothing_silent.${case} PROPERTIES LABELS reliability TIMEOUT 900)
endforeach()
# The two that run a whole scenario or study to its end (80 and 36 s under ASan) stay in the
# release stage; their siblings, quick refusals, run under the sanitizers.
set_tests_properties(reliability.nothing_silent.unreachable_later_waypoint reliability.nothing_silent.study_reaching_no_target
                     PROPERTIES LABELS "reliability;asan_skip")

# Hostile inputs (issue 13): each case generates one bad input and runs every command that reads
# it; each must exit 2 with the same one-line message and leave previous outputs as they were.
set(hostile_cases
    corrupt_mesh corrupt_volume mesh_link_loop mesh_is_a_directory volume_is_a_fifo label_table_is_a_fifo
    scenario_is_a_fifo label_image_is_a_fifo duplicate_section rate_999 stiffness_1e12 duration_1e300
    unknown_tool_link untouchable_label_in_the_wrong_case label_without_voxels mesh_in_the_wrong_unit
    deep_urdf_chain)
foreach(case ${hostile_cases})
  add_test(NAME reliability.hostile.${case}
           COMMAND ${HAPNAV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs_test.py $<TARGET_FILE:hapnav>
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(reliability.hostile.${case} PROPERTIES LABELS reliability TIMEOUT 900)
endforeach()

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

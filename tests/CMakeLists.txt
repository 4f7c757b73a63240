add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(intruder)
add_subdirectory(netns)
add_subdirectory(compose)
add_subdirectory(cyclone)
add_subdirectory(security)

# A user's bad input to `arl experiment` (issue 7, part 5): each gets a message naming what is
# wrong, before any rollout runs (the output-folder check: a folder inside a regular file).
function(arl_cli_case name expected)
  add_test(NAME cli.experiment_${name}
           COMMAND arl experiment ${PROJECT_SOURCE_DIR}/configs/via1_budget5.txtpb ${ARGN})
  set_tests_properties(cli.experiment_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}"
                       LABELS unit)
endfunction()
add_dependencies(arl_unit_tests arl)  # the cli.* cases are unit tests too
set(cli_out --out ${CMAKE_BINARY_DIR}/cli-test-out)
arl_cli_case(seeds_zero "--seeds must be at least 1, got 0" --seeds 0 ${cli_out})
arl_cli_case(jobs_negative "--jobs must be at least 1 [(]or 0: one per core[)], got -1" --jobs -1 ${cli_out})
arl_cli_case(out_not_creatable "cannot create the output folder"
             --out ${PROJECT_SOURCE_DIR}/README.md/results)
arl_cli_case(xi_nan "config field 'query.xi' must be a finite number" --set "query { xi: nan }" ${cli_out})
arl_cli_case(link_length_inf "config field 'task.five_link.link_length' must be a finite number"
             --set "task { five_link { link_length: inf } }" ${cli_out})

# One room per task (issue 16): outside sim/<task>/ nothing in services/, clients/ or hardware/
# names a task (its headers, its config field, its name in the page).
add_test(NAME lint.task_rooms COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/task_rooms.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.task_rooms PROPERTIES LABELS unit)

# The floors of docs/DESIGN.md "Layout": no include runs from a lower room to a higher one.
add_test(NAME lint.floors COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/floors.py ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.floors PROPERTIES LABELS unit)

# The MPI build's tests (WENN_MPI; `./setup.sh --mpi`, docs/ARCHITECTURE.md, "Over several
# processes"): fields run over 2 and 3 ranks (more than the cores: oversubscribed) give
# the run file one process gives, every dataset and attribute; the files verify and
# replay in one process; a rank that fails or dies ends every rank and leaves no file.
add_executable(field_case field_case.cpp)
target_link_libraries(field_case PRIVATE wenn_tools wenn_mpi wenn_runfile wenn_warnings)

set(same ${CMAKE_CURRENT_SOURCE_DIR}/same_file.sh $<TARGET_FILE:field_case> $<TARGET_FILE:wenn>
  ${MPIEXEC_EXECUTABLE})
# name | field_case arguments. Every case runs with each stepper and each neighbourhood.
set(cases
  "2d|--dims 61,47 --density 0.25 --seed 11"
  "2d_periodic_axis0|--dims 40,31 --periodic 1,0 --density 0.2 --seed 12"
  "3d_periodic_theta|--dims 17,13,11 --periodic 0,0,1 --density 0.25 --seed 13"
  "3d_periodic_axis0|--dims 12,10,9 --periodic 1,0,1 --density 0.2 --seed 14"
  "4d|--dims 9,8,7,6 --density 0.2 --seed 15"
  "4d_periodic|--dims 7,6,5,5 --periodic 1,0,0,1 --density 0.15 --seed 16"
  "thin_slabs|--dims 3,50 --density 0.1 --seed 17"
  "thin_slabs_periodic|--dims 3,40 --periodic 1,0 --density 0.1 --seed 18"
  "empty_slab|--dims 2,45 --density 0.1 --seed 19"
  "threads|--dims 300,200 --density 0.3 --seed 20 --threads 2"
  # More than 2^20 log entries: the ranks hand their logs to the file in batches.
  "log_in_batches|--dims 1200,1000 --density 0.05 --seed 21")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 args)
  separate_arguments(args UNIX_COMMAND "${args}")
  set(modes sweep event)
  if(name STREQUAL "log_in_batches")
    set(modes event) # the sweep takes a minute on a field this size
  endif()
  foreach(mode IN LISTS modes)
    foreach(k 1 2)
      add_test(NAME mpi_same_file_${name}_${mode}_k${k}
        COMMAND ${same} "2 3" ${args} --mode ${mode} --k ${k})
      set_tests_properties(mpi_same_file_${name}_${mode}_k${k} PROPERTIES LABELS mpi
        PROCESSORS 2)
    endforeach()
  endforeach()
endforeach()

# `wenn simulate` itself under mpirun.
foreach(check same_file bad_input rank_refuses rank_lacks_map rank_dies)
  add_test(NAME mpi_cli_${check}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:wenn> ${MPIEXEC_EXECUTABLE} ${check})
  set_tests_properties(mpi_cli_${check} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300)
endforeach()

# Case 8's coordination field (3-D, 26 neighbours), as `wenn plan` computes it in one
# process, run over the ranks.
add_test(NAME mpi_case8_plan
  COMMAND $<TARGET_FILE:wenn> plan ${PROJECT_SOURCE_DIR}/scenarios/case8.ws --mode event
    --out ${CMAKE_CURRENT_BINARY_DIR}/case8.h5)
set_tests_properties(mpi_case8_plan PROPERTIES FIXTURES_SETUP mpi_case8 LABELS mpi)
foreach(mode sweep event)
  add_test(NAME mpi_same_file_case8_coordination_${mode}
    COMMAND ${same} "2 3" --from ${CMAKE_CURRENT_BINARY_DIR}/case8.h5 --field coordination
      --mode ${mode})
  set_tests_properties(mpi_same_file_case8_coordination_${mode} PROPERTIES
    FIXTURES_REQUIRED mpi_case8 LABELS mpi PROCESSORS 2)
endforeach()

# `wenn plan` over ranks, each rank holding its slab of the coordination space: case 8
# (three cars, fine axes), two robots where one must wait (crossing), two groups
# (two_pairs), a swap that has no schedule (corridor_swap, exit 3), each with both
# steppers; four robots over cells of conflict stretches (scale4, a 4-D field of 80
# neighbours) with the event stepper alone, as the sweep takes 150 s on it.
foreach(sc IN ITEMS scenarios/case8.ws scenarios/crossing.ws tests/tools/fixtures/two_pairs.ws
                    scenarios/corridor_swap.ws scenarios/scale4.ws)
  get_filename_component(name ${sc} NAME_WE)
  set(modes "event sweep")
  if(name STREQUAL "scale4")
    set(modes "event")
  endif()
  add_test(NAME mpi_cli_plan_${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:wenn> ${MPIEXEC_EXECUTABLE} plan
      ${PROJECT_SOURCE_DIR}/${sc} ${modes})
  set_tests_properties(mpi_cli_plan_${name} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 600)
endforeach()
# Case 8 at one cell a sample: the whole space is estimated at 188 MiB, a rank's share of
# two at 94 MiB.
add_test(NAME mpi_cli_plan_share
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:wenn> ${MPIEXEC_EXECUTABLE} plan_share
    ${PROJECT_SOURCE_DIR}/scenarios/case8.ws 120M 40M)
set_tests_properties(mpi_cli_plan_share PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 600)
# A 13 x 13 coordination space over 13 ranks (a row each) and 16 (three without one).
add_test(NAME mpi_cli_plan_thin_slabs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:wenn> ${MPIEXEC_EXECUTABLE} plan
    ${CMAKE_CURRENT_SOURCE_DIR}/crossing_thin.ws "event sweep" "13 16")
set_tests_properties(mpi_cli_plan_thin_slabs PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 600)

# wenn plan's coordination solver over ranks against schedule() over the whole diagram:
# random diagrams of 2-4 robots (every outcome, backing up), both steppers, 2 and 3 ranks.
add_executable(schedule_case schedule_case.cpp)
target_link_libraries(schedule_case PRIVATE wenn_tools wenn_mpi wenn_warnings)
foreach(np 2 3)
  add_test(NAME mpi_schedule_random_${np}
    COMMAND ${MPIEXEC_EXECUTABLE} -q --allow-run-as-root --oversubscribe -np ${np}
      $<TARGET_FILE:schedule_case> 1 300)
  set_tests_properties(mpi_schedule_random_${np} PROPERTIES LABELS mpi PROCESSORS 2
    ENVIRONMENT OMPI_MCA_btl_vader_single_copy_mechanism=none)
endforeach()

# The MPI build installed: a project of its own builds against wenn::mpi and runs.
add_test(NAME mpi_install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND}
    ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi_install PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300)

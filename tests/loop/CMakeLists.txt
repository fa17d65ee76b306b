# Loop tests: golden recordings, fault injection, stage timing, the binary's body. The allocation test is
# its own executable because it replaces the global operator new.
add_executable(taskrec_loop_tests test_loop.cpp test_app.cpp test_two_kinects.cpp test_scenarios.cpp
  test_golden.cpp test_event_schema.cpp test_scheduler.cpp test_score_events.cpp test_stream_faults.cpp)
target_link_libraries(taskrec_loop_tests PRIVATE taskrec_test_main taskrec_app taskrec_tool_common taskrec_score_events)
target_include_directories(taskrec_loop_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_loop_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_loop_tests)

add_executable(taskrec_loop_alloc_tests test_loop_alloc.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_loop_alloc_tests PRIVATE taskrec_test_main taskrec_app taskrec_tool_common)
target_include_directories(taskrec_loop_alloc_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_loop_alloc_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_loop_alloc_tests)

# The live view (OpenCV): its picture of a scenario's cycles.
if(TASKREC_WITH_OPENCV)
  add_executable(taskrec_view_tests test_view.cpp)
  target_link_libraries(taskrec_view_tests PRIVATE taskrec_test_main taskrec_app)
  target_include_directories(taskrec_view_tests PRIVATE ${TASKREC_ROOT})
  target_compile_definitions(taskrec_view_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
    TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
  doctest_discover_tests(taskrec_view_tests)
endif()

# The binary as a process: help, a short fast simulated run, and the exit code of a missing recording.
add_test(NAME "taskrec binary: --help exits 0" COMMAND taskrec --help)
add_test(NAME "taskrec binary: 60 fast simulated cycles exit 0" COMMAND taskrec --fast --frames 60 --quiet)
add_test(NAME "taskrec binary: a missing recording exits 2"
  COMMAND sh -c "\"$1\" --replay /nonexistent/recording --fast; test $? -eq 2" sh $<TARGET_FILE:taskrec>)

# The runtime as a service: the systemd notifications from the loop and the datagram events to a listener.
add_executable(taskrec_deploy_tests test_deploy.cpp)
target_link_libraries(taskrec_deploy_tests PRIVATE taskrec_test_main taskrec_app taskrec_listen)
target_include_directories(taskrec_deploy_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_deploy_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_deploy_tests)

# Signals as systemd sends them: SIGHUP is refused with a message and the run goes on; SIGTERM ends it
# cleanly, with the stats event last and exit status 0. The run is in real time, and the signals are sent
# once its first frame event is written (the handlers are in place by then).
add_test(NAME "taskrec binary: SIGHUP is refused with a message, SIGTERM ends the run cleanly with its stats"
  COMMAND sh -c "f=\"\${TMPDIR:-/tmp}/taskrec_$$_signals\"; \"$1\" --events \"$f.jsonl\" --quiet 2> \"$f.err\" & p=$!; n=0; while [ $n -lt 300 ] && ! grep -q '\"type\":\"frame\"' \"$f.jsonl\" 2>/dev/null; do sleep 0.1; n=$((n+1)); done; kill -HUP $p; sleep 1; kill -TERM $p; wait $p; r=$?; tail -n 1 \"$f.jsonl\" | grep -q '\"type\":\"stats\"' && grep -q 'SIGHUP ignored' \"$f.err\" && grep -q 'interrupted after' \"$f.err\"; ok=$?; rm -f \"$f.jsonl\" \"$f.err\"; test $r -eq 0 && test $ok -eq 0"
  sh $<TARGET_FILE:taskrec>)

add_test(NAME "taskrec-score: a missing events file exits 2 with a message naming it"
  COMMAND sh -c "\"$1\" --events /nonexistent/events.jsonl --scenario \"$2\" 2> \"$3\"; test $? -eq 2 && grep -q '/nonexistent/events.jsonl: not a regular file' \"$3\""
  sh $<TARGET_FILE:taskrec-score> ${TASKREC_ROOT}/config/scenarios/prepare_tea_1.yaml ${CMAKE_CURRENT_BINARY_DIR}/score_missing.err)

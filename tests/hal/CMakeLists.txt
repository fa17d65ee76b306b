# HAL tests: the contract suite against each backend, the replay format on the real NYU frame, the
# simulated kitchen. The libfreenect backend runs the same contract through Debian's fakenect in its own
# executable, with fakenect's libfreenect.so put first on LD_LIBRARY_PATH.
add_executable(taskrec_hal_tests test_contract.cpp test_replay.cpp test_sim.cpp test_labels.cpp)
target_link_libraries(taskrec_hal_tests PRIVATE taskrec_test_main taskrec_runtime_io taskrec_hal_fake
  taskrec_hal_replay)
target_include_directories(taskrec_hal_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_hal_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_hal_tests)

find_file(TASKREC_FAKENECT_LIBRARY libfreenect.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/fakenect /usr/lib/fakenect /usr/local/lib/fakenect
  NO_DEFAULT_PATH)
if(TASKREC_FAKENECT_LIBRARY)
  get_filename_component(TASKREC_FAKENECT_DIR ${TASKREC_FAKENECT_LIBRARY} DIRECTORY)
  add_executable(taskrec_freenect_tests test_freenect.cpp)
  target_link_libraries(taskrec_freenect_tests PRIVATE taskrec_test_main taskrec_app ${CMAKE_DL_LIBS})
  target_include_directories(taskrec_freenect_tests PRIVATE ${TASKREC_ROOT})
  target_compile_definitions(taskrec_freenect_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
    TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
  doctest_discover_tests(taskrec_freenect_tests PROPERTIES
    ENVIRONMENT "LD_LIBRARY_PATH=${TASKREC_FAKENECT_DIR};TASKREC_EXPECT_FAKENECT=1")
else()
  message(WARNING "fakenect's libfreenect.so not found (Debian: libfreenect-dev): the libfreenect backend's "
                  "tests are not built")
endif()

# The datagram event sink and taskrec-listen's receiving end; counts allocations per line.
add_executable(taskrec_datagram_tests test_datagram_sink.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_datagram_tests PRIVATE taskrec_test_main taskrec_listen)
target_include_directories(taskrec_datagram_tests PRIVATE ${TASKREC_ROOT})
doctest_discover_tests(taskrec_datagram_tests)

# The service notifications through libsystemd against a local NOTIFY_SOCKET.
add_executable(taskrec_systemd_tests test_systemd_notifier.cpp)
target_link_libraries(taskrec_systemd_tests PRIVATE taskrec_test_main taskrec_hal_systemd)
target_include_directories(taskrec_systemd_tests PRIVATE ${TASKREC_ROOT})
doctest_discover_tests(taskrec_systemd_tests)

# hal/: the hardware abstraction. The top folder holds interfaces only; each backend is its own library,
# and the binary picks one at start-up (--hal sim|kinect|replay), never an #if in the logic.
# common/ holds what several backends share: the Kinect's depth coding, clocks, event sinks, POSIX file I/O.
add_library(taskrec_hal_common STATIC
  common/kinect_model.cpp
  common/clocks.cpp
  common/event_sinks.cpp
  common/datagram_sink.cpp
  common/raw_file.cpp
  common/excerpt.cpp
  common/names.cpp
)
target_include_directories(taskrec_hal_common PUBLIC $<BUILD_INTERFACE:${TASKREC_ROOT}>)
target_compile_options(taskrec_hal_common PRIVATE -fno-exceptions)

# Recordings in fakenect's format: reading (the replay backend) and writing (--record).
add_library(taskrec_hal_replay STATIC
  replay/fakenect_format.cpp
  replay/replay_recording.cpp
  replay/recording_writer.cpp
  replay/labels.cpp
)
target_link_libraries(taskrec_hal_replay PUBLIC taskrec_hal_common)
target_compile_options(taskrec_hal_replay PRIVATE -fno-exceptions)

# The simulated kitchen: a full backend on a virtual clock.
add_library(taskrec_hal_fake STATIC
  fake/geometry.cpp
  fake/kitchen.cpp
  fake/choreography.cpp
  fake/renderer.cpp
  fake/sim_kitchen.cpp
)
target_link_libraries(taskrec_hal_fake PUBLIC taskrec_hal_common)
# The renderer never relies on errno from sqrt or on floating-point traps: without them sqrt is one
# instruction and the per-pixel loops need no checks.
target_compile_options(taskrec_hal_fake PRIVATE -fno-exceptions -fno-math-errno -fno-trapping-math)

# The real Kinect v1 through libfreenect (tested in CTest through Debian's fakenect stand-in library).
add_library(taskrec_hal_freenect STATIC
  freenect/freenect_camera.cpp
)
target_link_libraries(taskrec_hal_freenect PUBLIC taskrec_hal_common PkgConfig::FREENECT)
target_compile_options(taskrec_hal_freenect PRIVATE -fno-exceptions)

# The service manager's notifications (READY, WATCHDOG, STOPPING) through libsystemd's sd_notify: well kept,
# in Debian, and a no-op outside systemd.
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(taskrec_hal_systemd STATIC common/systemd_notifier.cpp)
target_include_directories(taskrec_hal_systemd PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_hal_systemd PUBLIC PkgConfig::SYSTEMD)
target_compile_options(taskrec_hal_systemd PRIVATE -fno-exceptions)

# taskrec runtime configuration with two Kinects, the paper's set-up: one watching the table, one the person.
# Identical to runtime.yaml (documented there) but for the `grab_person` stage and the `person_camera`
# section at the end; tests/loop checks that they differ in nothing else. Run it with
#   build/bin/taskrec --config config/runtime_two_kinects.yaml

model: kitchen.yaml                        # the task model (DBN) the loop recognises tasks with
scenario: scenarios/prepare_tea_2.yaml     # the scenario `--hal sim` plays when --scenario is not given

loop:
  frame_period_us: 33333     # one cycle per Kinect frame: 30 Hz. [1000, 1000000], default 33333
  watchdog_us: 100000        # a device that delivered nothing for this long is reported stalled.
                             # [1000, 10000000], default 100000 (three frames)
  time_jump_us: 10000000     # a frame this far ahead of the clock (a recording's time jumps), or a clock this
                             # far past the cycle's slot (the process was stopped): one `time_jump` fault and
                             # the cycle clock resynchronises, instead of pacing the gap cycle by cycle.
                             # Shorter gaps are paced (missing frames). [1000000, 86400000000], longer than
                             # watchdog_us, default 10000000 (10 s)
  frame_event_every: 1       # a `frame` event every N frames; 0 writes none. [0, 100000], default 1
  # The stage table (the scheduler's, docs/loop.md), run in this order every cycle whose number modulo
  # `divider` is `offset` ([0, divider), default 0: stages of a lower rate spread over the cycles); a row
  # `after: STAGE` is a continuation, run `offset` (>= 1) cycles after each cycle in which STAGE (listed
  # above) began work split over cycles, and STAGE waits for its last continuation. A run
  # longer than `budget_us` (microseconds, [1, 10000000]) is an overrun: counted, reported, never skipped
  # (a skipped stage would make replays depend on the machine's speed).
  stages:
    - name: grab             # the HAL's camera: waits for and converts a frame (renders it, in simulation)
      divider: 1
      budget_us: 8000
    - name: grab_person      # the person camera (person_camera: below): its frame; the skeleton comes from it
      divider: 1
      budget_us: 8000
    - name: check            # the frame's sanity: timestamps, all-zero or out-of-range depth, NaN joints
      divider: 1
      budget_us: 1500
    - name: depth_skeleton   # the joints found in the depth (algo/body, docs/depth_skeleton.md), for a HAL
      divider: 1             # without a skeleton source (a Kinect v1): on the person camera's frame, else the
      budget_us: 3000        # table camera's; the first freenect.background_frames learn the empty scene
    - name: skeleton         # the HAL skeleton source's joints (or depth_skeleton's): finite, in the table
      divider: 1             # camera's frame
      budget_us: 200
    - name: gestures         # the eight gesture HMMs and the spotter on the skeleton: `action` events; the
      divider: 1             # point gesture raises the recognition signal
      budget_us: 500
    - name: objects          # on the first cycle, each point gesture and a resting hand thought to hold
                             # an object (docs/loop.md): the segmentation of the table camera's frame, over
      divider: 1             # three cycles: here its first part, depth to points and the voxel grid; at most
      budget_us: 5000        # 3.9 ms a cycle for the three (docs/loop.md)
    - name: objects_clusters # the second part, the cycle after `objects` began a segmentation (a
      after: objects         # continuation: `offset` cycles after it): the voxels above the plane, the clusters
      offset: 1
      budget_us: 5000
    - name: objects_person   # the third part, two cycles after: the clusters' colours and which are the
      after: objects         # person (the segmented frame's joints)
      offset: 2
      budget_us: 5000
    - name: recognize        # then, over the next cycles, the descriptor and the SVM of
      divider: 1             # perception.recognize_per_cycle clusters a cycle; the new scene replaces the
      budget_us: 6000        # old one when all are done: the `objects` event
    - name: track            # the particle filter on the object in the right hand: `tracked` events
      divider: 1
      budget_us: 1500
    - name: task             # a spotted take/release/pour/cut with the tracked object's class probabilities
      divider: 1             # -> the task DBN (`observation`, `step`); the corrected object label goes back
      budget_us: 1000        # to the tracked object
    - name: oracle_perception  # only without real perception (no gesture models, or a HAL without a skeleton):
      divider: 1               # the simulator's true (action, object) steps the DBN instead, labelled
      budget_us: 2000          # "oracle" in every event and summary. Disabled when `task` runs.
    - name: record           # --record DIR: the frame, skeleton and truth in fakenect's format
      divider: 1
      budget_us: 10000
    - name: frame_event      # the `frame` event (every `frame_event_every` frames)
      divider: 1
      budget_us: 1000

# Perception. Relative paths are from this file's folder; an empty path turns the stage off.
perception:
  gestures: gestures.yaml    # the gesture HMMs, written by taskrec-train-gestures
  objects: objects_svm.yaml  # the object SVM, written by taskrec-train-objects
  voxel_m: 0.01              # segmentation voxel, m, [0.002, 0.2], default 0.01
  plane_distance_m: 0.01     # a point this near the table plane is on it, m, [0.001, 0.2], default 0.01
  tolerance_m: 0.02          # cluster tolerance, m, [0.002, 0.8] (at most 4 voxels), default 0.02
  min_cluster_points: 30     # smaller clusters are dropped, downsampled points, [1, 1e6], default 30: the
                             # knife seen edge-on has ~40 at 1 cm voxels
  workspace_min_m: [-0.9, -1.0, 0.5]  # the workspace in the table camera's frame (x right, y down, z
  workspace_max_m: [0.9, 1.0, 1.9]     # forward), m: points outside are not segmented. z up to 1.9 keeps
                             # the table and cuts the floor (nearest at z = 2 m from the simulated tripod),
                             # whose plane would otherwise outvote the table; taskrec-train-objects renders
                             # its views with the same crop
  recognize_per_cycle: 3     # clusters described and classified per cycle, [1, 64], default 3 (about 1.5 ms
                             # each here), so a cycle with a segmentation stays within the 10 ms target
  particles: 256             # the tracker's particles, [1, 4096] (capacity kMaxParticles), default 256
  grasp_radius_m: 0.12       # a take takes the object whose centre comes this near the hand's reach, m,
                             # [0.01, 1], default 0.12 (objects on the table stand 6 cm or more apart)
  reach_m: 0.10              # the hand's reach: the segment from the hand along the forearm (the fingers),
                             # m, [0, 1], default 0.10; 0 uses the hand's position alone
  track_window_m: 0.25       # half size of the cube around the tracked object given to the tracker, m
  track_stride: 2            # pixel stride in that window, [1, 16], default 2

# The Kinect v1's optics and depth coding (hal/common/kinect_model.hpp). Depth is delivered in millimetres
# along the optical axis, registered to the colour image.
kinect:
  rgb:                       # colour camera intrinsics, pixels; the simulator renders with these too
    fx: 525.0                # [100, 2000], default 525 (the common Kinect v1 value)
    fy: 525.0
    cx: 319.5                # [0, 640]
    cy: 239.5                # [0, 480]
  depth:                     # IR (depth) camera intrinsics: libfreenect's glpclview.c values
    fx: 594.21
    fy: 591.04
    cx: 339.5
    cy: 242.7
  # depth_m = 1 / (disparity_a * raw + disparity_b) for raw 11-bit disparity (FREENECT_DEPTH_11BIT; 2047 =
  # no reading): libfreenect's glpclview.c fit. The NYU toolbox's 351.3 / (1092.5 - raw), calibrated on
  # another Kinect, gives the same 3.27 m at the NYU frame's median raw 985 but parts by up to 4.4 % at its
  # nearest value (raw 839) and 5.8 % at 0.7 m: calibrate these two per device (tests/hal compares both).
  disparity_a: -0.0030711    # 1/m per disparity unit, [-1, 0]
  disparity_b: 3.3309495     # 1/m, [0, 100]
  min_depth_mm: 400          # nearer readings are no reading (the Kinect's range), [0, 20000], default 400
  max_depth_mm: 8000         # farther readings are no reading, [0, 20000], default 8000
  # Registration, depth camera -> colour camera: p_rgb = R p_depth + t. The Kinect's IR camera sits about
  # 2.5 cm beside the colour camera (NYU toolbox); rotation row-major.
  rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]
  translation_m: [-0.025, 0.0, 0.0]

# The simulated Kinect (--hal sim) in the kitchen's world frame: x to the camera's right, y away from it
# towards the table (0.95-1.55 m) and the person (1.72 m), z up (the counter top is at 0.90 m).
sim:
  camera_position_m: [0.0, 0.0, 1.45]   # metres; y below 0.65 (in front of the table). Default [0, 0, 1.45]
  camera_pitch_deg: 17.19               # degrees down from horizontal, [-80, 80]. Default 17.19 (0.30 rad)

# The real-time mode (or --realtime): before the loop starts, the binary locks its memory
# (mlockall(MCL_CURRENT | MCL_FUTURE)), touches `stack_prefault_kib` of stack, runs under SCHED_FIFO at
# `priority` and, if `cpu` >= 0, on that CPU only. A missing permission (CAP_IPC_LOCK / RLIMIT_MEMLOCK,
# CAP_SYS_NICE / RLIMIT_RTPRIO) is one line naming it, and the run goes on without it, unless `required`.
realtime:
  enabled: 0                 # 0 or 1 (--realtime sets it), default 0
  priority: 50               # SCHED_FIFO priority, [1, 99], default 50
  cpu: -1                    # pin to this CPU, [-1, 1023]; -1 = no affinity (default)
  stack_prefault_kib: 512    # stack touched before the loop, [0, 8192], default 512
  required: 0                # 1: a missing permission ends the run (exit 2); default 0 (warn, go on)

# The real Kinect through libfreenect (--hal kinect): the table camera (and the only one without person_camera).
freenect:
  device_index: 0            # libfreenect's index of the device, [0, 15], default 0
  reconnect_every: 30        # cycles between reconnection attempts of a lost device, [1, 100000], default 30
  background_frames: 30      # the skeleton from depth (a Kinect v1 has none; docs/depth_skeleton.md): the
                             # first N frames are learned as the empty scene, so start with nobody in view;
                             # [0, 1000], default 30; 0 = no skeleton (no gestures, no tracking)

# The second Kinect, watching the person from the side: libfreenect's device index, and its pose in the
# kitchen frame of `sim:` (x right of the table camera, y away from it, z up; metres and degrees). With
# --hal sim the simulator renders the same scene from this pose and gives the skeleton in this camera's
# frame; with --hal kinect the skeleton is found in this camera's depth. Either way the loop brings the
# joints into the table camera's frame through the two poses, so calibrate both in one frame.
person_camera:
  device_index: 1            # [0, 15], the table camera's is freenect.device_index
  position_m: [1.5, 1.2, 1.6]  # metres, beside the table at the person's right
  yaw_deg: -70               # about z from +y, [-180, 180]: -70 looks back across the table at the person
  pitch_deg: 12              # degrees down, [-80, 80]

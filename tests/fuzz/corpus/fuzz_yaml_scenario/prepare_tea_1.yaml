# Prepare Tea I, the paper's first experiment (Section IV): tea_1 of the training set, ambiguous with
# prepare coffee until the tea box is taken at slice 8.
#
# Scenario format (read by firmware_like/io/scenario_config.cpp):
#   name, task       the scenario's name and the task it performs (summaries and tests compare with it)
#   seed             the noise generator's seed: the same seed gives the same frames, byte for byte
#   script           the person's gestures in order: `gesture [object] [frames]`; gestures rest, take,
#                    release, cut, pour (right hand) and point, stop, start (left hand); objects as in
#                    config/kitchen.yaml; frames at 30 Hz, default per gesture (rest 30, take 45,
#                    release 40, cut 60, pour 60, point 30, stop 30, start 36). A take needs a free hand;
#                    release, cut and pour need the object in the hand.
#   noise            optional: sigma_a_m, sigma_b_per_m (depth noise sigma = a + b z^2, metres),
#                    edge_dropout (probability that a depth-edge pixel reads nothing), edge_threshold
#   faults           optional: injected faults, each `frame`, `kind` (drop, freeze_timestamp, zero_depth,
#                    out_of_range, nan_skeleton, vanish) and `frames` (default 1)
#   hard_to_see      optional: objects the depth sensor hardly sees (each of their pixels reads nothing with
#                    probability hard_to_see_dropout, [0, 1], default 1), as the paper's knife
# The point gesture before each take is the paper's recognition signal for the objects module.
name: prepare_tea_1
task: prepare_tea
seed: 1
script: [start, rest,
         point, take cup, release cup,
         point, take boiler, pour boiler, release boiler,
         point, take sugar_box, release sugar_box,
         point, take tea_box, release tea_box,
         rest, stop]

# taskrec task model: the kitchen case study of Magnanimo, Saveriano, Rossi and Lee (the paper in
# ../shared/paper). `taskrec-dbn` and the runtime read it; `taskrec-dbn filter --model config/kitchen.yaml`.
#
# Vocabularies. Both label vocabularies also hold `none` (no object / no action) at index 0, added by the
# loader: the subtask `nothing` is the pair (none, none) and must not be listed here.
objects: [cutting_board, apple, pear, knife, cup, boiler, sugar_box, tea_box, coffee_box, milk_container]
actions: [take, release, pour, cut]       # the actions the DBN sees; point/stop/start/rest are control gestures
tasks: [prepare_food, prepare_tea, prepare_coffee]

# Learning: every table is counted over the training sequences below with add-alpha smoothing.
model:
  # alpha: pseudo-count added to every cell of every table, > 0. Small, because three training sequences
  # per task are all the evidence there is and the paper's figures show near-certain predictions
  # (take knife at 99 % after release apple). docs/dbn.md lists the paper's results against alpha.
  alpha: 0.001
  # task_switching: how P(T_t | T_{t-1}, S_t) is learned. per_subtask: counted per (task, subtask), the
  # paper's CPT; a (task, subtask) pair training never showed is uniform over the tasks. pooled: one
  # switching probability for all, counted over every transition (training never switches, so it is
  # alpha / (transitions + 2 alpha)); better on long real sessions (docs/real-data.md). fixed: the same,
  # with the rate given as `switch_rate` (probability of a switch per slice, [0, 1)).
  task_switching: per_subtask
  # smoothing: how the subtask chain P(S_t | S_{t-1}, T) generalises beyond the counts. add_alpha: the
  # paper's add-alpha count above, kept here because three strict sequences per task are all this model
  # knows and the paper's figures (Tea II 99 % at slice 3, the knife corrected) need near-certain
  # transitions. witten_bell (the learner's default, what `taskrec-dbn train` writes for real data) or
  # deleted_interpolation: an interpolated back-off to the task's own step distribution P(S | T) and a
  # global_share of all tasks' steps, with the task persisting (switch_rate) and a switch restarting the
  # subtask chain (restart_rate); backoff_scale is Witten-Bell's beta. unknown_prior > 0 adds the
  # background task `unknown`. order: 2 (back-off only; 1 when absent) also conditions on the subtask
  # before the previous one where training showed that pair (context_scale: its Witten-Bell beta).
  # docs/dbn.md ("Learning") has the formulas and the paper's figures with each; docs/real-data.md the
  # measurements on real people.
  smoothing: add_alpha
  # storage: dense | sparse | auto (auto: sparse unless at least half of all transitions are listed).
  storage: auto
  # precision: auto | double | single, of the filter step (auto: single for sparse models of at least
  # 32,768 states |T|·|S|, capacity::kSinglePrecisionStates; so double here, as the paper's model is small).
  precision: auto
  # Observation channels P(O | S) and P(A | S): the classifier reports the true label with probability
  # 1 - confusion and each other label with confusion / (labels - 1). Range [0, 1).
  object_confusion: 0.01
  action_confusion: 0.01
  # Optional, instead of a confusion level: labelled classifier outputs, `TRUE OBSERVED` per entry, from
  # which P(O | S) (or P(A | S)) is learned by counting with the same alpha, e.g.
  #   object_outputs: [knife knife, knife cup, cup cup, apple pear]
  # (action_outputs likewise). The runtime's classifiers report such pairs on held-out data.

recognition:
  engine: exact                 # exact | bk (Boyen-Koller with T and S as separate clusters, the paper's)
  recognized_threshold: 0.6     # a task counts as recognised above this probability (the paper's 60 %)
  report_threshold: 0.05        # subtasks below this probability are not listed (the paper's 5 %)
  correction_floor: 0.01        # smallest correction coefficient of a label, [0, 1]
  evidence_floor: 1.0e-12       # evidence less probable than this is flagged inconsistent, > 0
  prediction_steps: 10          # horizon of n-step prediction and of the remaining sequence, 1..64

# Training sequences, three per task (the paper's synthetic training set). Each step is `action object`;
# the loader appends `nothing`, the final state of every sequence. No subtask repeats in adjacent steps
# (the paper's segmentation assumption; the loader refuses a repeat).
#
# What each choice serves, against the paper's statements about its training set:
#  - tea and coffee sequences are identical until the tea or coffee box is taken: each coffee sequence is
#    the tea sequence of the same number with tea_box replaced by coffee_box, so the two tasks are exactly
#    symmetric and tie to the last digit until a box is seen (Fig. 5);
#  - prepare food shares exactly two subtasks with the other tasks (take cup, release cup; `nothing`, the
#    final state of every sequence, is not counted): food_1 and food_2 use the cup, nothing else is shared;
#  - two of the three tea sequences end with the boiler (tea_2, tea_3), which is why `nothing` is among the
#    predictions after Release Boiler in Prepare Tea I (Fig. 6);
#  - no subtask repeats in adjacent slices.
#  - Prepare Tea I is tea_1 itself. Prepare Tea II (cup, tea box, boiler, sugar box) is in no sequence, but
#    each of its transitions is: cup -> tea box (tea_2), tea box -> boiler (tea_2, tea_3), boiler -> sugar box
#    (tea_1), so it is recognised from the tea box on (Fig. 7) and its predictions follow it (Fig. 8).
#  - every food sequence that has the apple takes the knife right after it, so the prediction after Release
#    Apple is Take Knife, which corrects the unknown object of the Prepare Food experiment (Fig. 9).
#  - milk_container is in the paper's object dataset but in no task: seeing it can only be a
#    misclassification (or a distractor in a scenario), explained by the observation confusion.
sequences:
  - name: tea_1   # the paper's Prepare Tea I
    task: prepare_tea
    steps: [take cup, release cup, take boiler, pour boiler, release boiler,
            take sugar_box, release sugar_box, take tea_box, release tea_box]
  - name: tea_2
    task: prepare_tea
    steps: [take cup, release cup, take tea_box, release tea_box, take boiler, pour boiler, release boiler]
  - name: tea_3
    task: prepare_tea
    steps: [take cup, release cup, take sugar_box, release sugar_box, take tea_box, release tea_box,
            take boiler, pour boiler, release boiler]
  - name: coffee_1
    task: prepare_coffee
    steps: [take cup, release cup, take boiler, pour boiler, release boiler,
            take sugar_box, release sugar_box, take coffee_box, release coffee_box]
  - name: coffee_2
    task: prepare_coffee
    steps: [take cup, release cup, take coffee_box, release coffee_box, take boiler, pour boiler, release boiler]
  - name: coffee_3
    task: prepare_coffee
    steps: [take cup, release cup, take sugar_box, release sugar_box, take coffee_box, release coffee_box,
            take boiler, pour boiler, release boiler]
  - name: food_1   # the paper's Prepare Food test sequence
    task: prepare_food
    steps: [take cutting_board, release cutting_board, take cup, release cup, take apple, release apple,
            take knife, cut knife, release knife]
  - name: food_2
    task: prepare_food
    steps: [take cutting_board, release cutting_board, take pear, release pear, take knife, cut knife,
            release knife, take cup, release cup]
  - name: food_3
    task: prepare_food
    steps: [take cutting_board, release cutting_board, take pear, release pear, take apple, release apple,
            take knife, cut knife, release knife]

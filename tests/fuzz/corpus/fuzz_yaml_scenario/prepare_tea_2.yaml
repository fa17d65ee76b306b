# Prepare Tea II, the paper's second experiment: a tea sequence in no training sequence (the boiler and
# the sugar swapped), recognised from slice 3, when the tea box is taken. Format: prepare_tea_1.yaml.
name: prepare_tea_2
task: prepare_tea
seed: 2
script: [start, rest,
         point, take cup, release cup,
         point, take tea_box, release tea_box,
         point, take boiler, pour boiler, release boiler,
         point, take sugar_box, release sugar_box,
         rest, stop]

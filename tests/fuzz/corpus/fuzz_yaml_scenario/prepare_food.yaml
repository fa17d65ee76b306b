# Prepare Food, the paper's third experiment: food_1, the knife being the object the real Kinect could
# hardly see. Here the simulated depth sensor misses every pixel of the knife (hard_to_see), so the objects
# module finds no knife at all and the DBN's correction has to restore it (issue 6's test). Format:
# prepare_tea_1.yaml.
name: prepare_food
task: prepare_food
seed: 3
hard_to_see: [knife]
hard_to_see_dropout: 1.0
script: [start, rest,
         point, take cutting_board, release cutting_board,
         point, take cup, release cup,
         point, take apple, release apple,
         point, take knife, cut knife, release knife,
         rest, stop]

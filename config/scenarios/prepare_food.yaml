# Prepare Food, the paper's third experiment: food_1, the knife being the object the real Kinect could
# hardly see (issue 6 tests the DBN's correction of it). Format: prepare_tea_1.yaml.
name: prepare_food
task: prepare_food
seed: 3
script: [start, rest,
         point, take cutting_board, release cutting_board,
         point, take cup, release cup,
         point, take apple, release apple,
         point, take knife, cut knife, release knife,
         rest, stop]

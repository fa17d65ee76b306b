# Our own: Prepare Coffee (coffee_2 of the training set) by a person who also moves the milk carton, which
# belongs to no task, and pauses between subtasks. Checks that a distractor object and longer rests do not
# make the loop or the DBN lose the task. Format: prepare_tea_1.yaml.
name: prepare_coffee_milk
task: prepare_coffee
seed: 4
script: [start, rest 45,
         point, take cup, release cup, rest 20,
         point, take coffee_box, release coffee_box,
         point, take boiler, pour boiler, release boiler, rest 20,
         point, take milk_container 50, release milk_container,
         rest, stop]

Include='../robots/baxter.g'

# Problem 05: throwing (or hitting) into a bucket. Goal: (on blueBall bucket).
# The blue ball is within reach of baxterL; the bucket lies 1.7 m in front of the base on the right,
# about .64 m out of reach of either gripper. A good plan: grasp blueBall with baxterL and throw it so
# that it lands on the bucket (throw, place3); alternatives hit it there with the stick held by baxterR.

body blueBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[0 0 1] contact, logical={ object } }
joint (table1 blueBall) { from=<T t(0 0 .02) t(-.3 .5 .02)> type=JT_rigid }

body stick { type=ST_ssBox size=[.8 .04 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 stick) { from=<T t(0 0 .02) t(-.5 -.5 .02)> type=JT_rigid }

# The target: a flat .3 x .3 m plate, a support.
body bucket { type=ST_ssBox size=[.3 .3 .04 .01] color=[.2 .6 .2] fixed, contact, logical={ table } }
joint (table1 bucket) { from=<T t(0 0 .02) t(.5 -.8 .02)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 03: a straight stick and a sheet of paper. Goal: (held redBall).
# The red ball lies 1.5 m in front of the base, about .42 m out of reach; a straight stick (can push,
# not pull) lies within reach of baxterR; a thin paper sheet (an object and a support) lies on the
# left, its near end within reach of baxterL. A good plan: grasp the stick, push or hit the ball onto
# the far end of the paper (or straight into reach), pull the paper in (graspSlide), grasp redBall.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 0 .02)> type=JT_rigid }

body stick { type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 stick) { from=<T t(0 0 .02) t(-.3 -.7 .02)> type=JT_rigid }

# 1 m x .2 m, 4 mm thick; hard to pick up (see problem 14 for the same sheet with a handle).
body paper { type=ST_ssBox size=[1. .2 .004 .001] color=[.9 .9 .85] contact, logical={ object, table } }
joint (table1 paper) { from=<T t(0 0 .02) t(-.2 .7 .002)> type=JT_rigid }

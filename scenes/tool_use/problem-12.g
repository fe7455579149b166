Include='../robots/baxter.g'

# Problem 12: a straight stick, the ball off to the left. Goal: (held redBall).
# The red ball lies 1.5 m in front of the base and .5 m to the left, about .42 m beyond baxterL's
# reach; stick1 lies within reach of baxterR. A good plan: grasp stick1 with baxterR, push or hit the
# ball towards the robot (push / hitSlide on table1), then grasp redBall with baxterL.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 .5 .02)> type=JT_rigid }

body stick1 { type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 stick1) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }

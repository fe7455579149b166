Include='../robots/baxter.g'

# Problem 02: the hook of problem 01, and the red ball on top of a tall box. Goal: (held redBall).
# The box (.4 m high, a support, fixed) stands 1.5 m in front of the base; the ball on it is about .3 m
# out of reach of both grippers. A good plan: grasp the hook with baxterR, knock or pull the ball off
# the box with stickTip so that it lands on the table within reach (hit, place3 on table1), grasp it.

body world { type=marker size=[.3] }   # visual marker at the world origin

body box { type=ST_ssBox size=[.3 .3 .4 .02] color=[.55 .5 .4] fixed, contact, logical={ table } }
joint (table1 box) { from=<T t(0 0 .02) t(.3 0 .2)> type=JT_rigid }

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (box redBall) { from=<T t(0 0 .2) t(0 0 .02)> type=JT_rigid }

body nostick {}
shape stick (nostick) { rel=<T t(0 0 0)> type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickTip (nostick) { rel=<T t(.4 .1 0) d(90 0 0 1)> type=ST_ssBox size=[.2 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 nostick) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }

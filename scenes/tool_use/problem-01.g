Include='../robots/baxter.g'

# Problem 01: tool use with an L-shaped hook. Goal: (held redBall).
# The red ball lies on the table 1.2 m in front of the base, about .2 m beyond what the left gripper can
# reach (and .45 m beyond the right one); the hook lies within reach of the right gripper only.
# A good plan: grasp the hook (stick) with baxterR, perhaps hand it over to baxterL, bring the ball
# closer with stickTip (push or hitSlide on table1), then grasp redBall.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(0 .7 .02)> type=JT_rigid }

# Hook: an .8 m shaft with a .2 m tip at its far end, at right angles.
body nostick {}
shape stick (nostick) { rel=<T t(0 0 0)> type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickTip (nostick) { rel=<T t(.4 .1 0) d(90 0 0 1)> type=ST_ssBox size=[.2 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 nostick) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }

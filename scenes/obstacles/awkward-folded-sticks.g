Include='../robots/baxter.g'

# Obstacles: two sticks attached side by side. Goal: (held redBall).
# Tests break then re-attach: two .4 m sticks start attached folded, stickB lying alongside stickA
# (their 6 cm wide caps face to face along their sides, leaving 7 cm between the shafts for the
# fingers that grasp shaftA), so the tool is only .4 m long; the red ball lies 1.6 m
# in front of the base, about .5 m beyond the reach of either gripper and beyond the folded tool.
# Joined end to end the sticks reach .8 m.
# A good plan: grasp stickA (shaftA) with baxterL, break stickB off (break endA baseB), let it land on
# the table (place3 baseB table1), attach it in line (attach endA baseB), pull the ball in with shaftB
# (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.4 0 .02)> type=JT_rigid }

# stickA: a .36 m shaft and a 4 cm end cap, 6 cm wide, jutting out on stickB's side.
body stickA {}
shape shaftA (stickA) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.36 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape endA (stickA) { rel=<T t(.18 .0175 0)> type=ST_ssBox size=[.04 .06 .04 .01] color=[.9 .7 .3] contact, logical={ attachable } }
joint (table1 stickA) { from=<T t(0 0 .02) t(-.5 .3 .02)> type=JT_rigid }

# stickB: a 4 cm base cap (6 cm wide) and a .36 m pushing shaft, turned 180 degrees beside stickA,
# its base cap against the side of endA.
body stickB {}
shape baseB (stickB) { rel=<T t(-.18 .0175 0)> type=ST_ssBox size=[.04 .06 .04 .01] color=[.9 .7 .3] contact, logical={ object, attachable } }
shape shaftB (stickB) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.36 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (stickA stickB) { from=<T t(0 .095 0) d(180 0 0 1)> type=JT_rigid attached=[endA baseB] }

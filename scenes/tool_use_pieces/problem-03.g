Include='../robots/baxter.g'

# Problem 03 with a stick built of pieces. Goal: (held redBall).
# RSS'18 problem 03 (scenes/tool_use/problem-03.g) with the straight stick made of two attachable
# pieces that start attached end to end. Solvable with domains/tool_use.g and domains/tool_creation.g.
# The red ball lies 1.5 m in front of the base, about .42 m out of reach; the stick lies within reach
# of baxterR; a thin paper sheet (an object and a support) lies on the left, its near end within
# reach of baxterL.
# A good plan: grasp the stick (shaftA) with baxterR, push the ball with shaftB straight into reach
# (push on table1) or hit it onto the paper's far end (hit, place3 on paper) and pull the paper in
# (graspSlide), grasp redBall.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 0 .02)> type=JT_rigid }

# A straight .8 m stick of two .4 m pieces joined end to end: stickA (a pushing shaft and an end cap)
# and stickB (a base cap and a pushing shaft); the rigid joint's `attached=` names the touching caps.
body stickA {}
shape shaftA (stickA) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.36 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
shape endA (stickA) { rel=<T t(.18 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, logical={ attachable } }
body stickB {}
shape baseB (stickB) { rel=<T t(-.18 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, logical={ object, attachable } }
shape shaftB (stickB) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.36 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (stickA stickB) { from=<T t(.4 0 0)> type=JT_rigid attached=[endA baseB] }
joint (table1 stickA) { from=<T t(0 0 .02) t(-.5 -.7 .02)> type=JT_rigid }

# 1 m x .2 m, 4 mm thick; hard to pick up.
body paper { type=ST_ssBox size=[1. .2 .004 .001] color=[.9 .9 .85] contact, logical={ object, table } }
joint (table1 paper) { from=<T t(0 0 .02) t(-.2 .7 .002)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 04 with a stick built of pieces. Goal: (held redBall).
# RSS'18 problem 04 (scenes/tool_use/problem-04.g) with the straight stick made of two attachable
# pieces that start attached end to end. Solvable with domains/tool_use.g and domains/tool_creation.g.
# The red ball lies 1.5 m in front of the base, about .42 m out of reach; the stick lies within reach
# of baxterR; a .4 m high wall runs along the table's left side at y = .9.
# A good plan: grasp the stick (shaftA) with baxterR (maybe hand it over), push or hit the ball
# towards the robot with shaftB (push / hitSlide on table1, possibly sliding it along wall1), then
# grasp redBall with the free gripper.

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
joint (table1 stickA) { from=<T t(0 0 .02) t(-.4 -.7 .02)> type=JT_rigid }

# Wall: 2 m long, .4 m high, 5 cm thick (size before the 90 deg turn about x), with a foot plate
# lying on the table on its outer side.
body wall1 { type=ST_ssBox size=[2. .4 .05 .01] color=[.6 .6 .7] fixed, contact, logical={ wall, table } }
shape wall1Foot (wall1) { rel=<T t(0 -.19 -.1)> type=ST_ssBox size=[2. .02 .15 .005] color=[.6 .6 .7] contact }
joint (table1 wall1) { from=<T t(0 0 .02) t(0 .9 .2) d(90 1 0 0)> type=JT_rigid }

Include='../robots/baxter.g'

# Creation: a broken hook lying crosswise. Goal: (held redBall).
# Tests a different orientation: the shaft lies across the table (rotated 90 degrees, along y, its end
# cap on the left), the tip along the robot's forward axis. The red ball lies 1.4 m in front of the
# base and .55 m to the left, about .34 m beyond baxterL's reach and beyond the tip piece held alone.
# A good plan: grasp the shaft (stick) with baxterL or baxterR, attach tipBase to stickEnd, pull the
# ball in with stickTip (push on table1), grasp redBall with the other gripper.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.2 .55 .02)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.45 .0 .02) d(90 0 0 1)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.65 .65 .02)> type=JT_rigid }

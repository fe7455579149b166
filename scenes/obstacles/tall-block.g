Include='../robots/baxter.g'

# Obstacles: the ball on a tall block. Goal: (held redBall).
# Tests building a hook and knocking the ball down: the red ball lies on a fixed .4 m high box (a
# support), 1.5 m in front of the base and about .3 m beyond the reach of either gripper, and beyond
# the tip piece held alone. The hook's shaft and tip lie apart on the left.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, knock or pull the ball
# off the box with stickTip so that it lands on the table within reach (hit, place3 on table1), grasp
# redBall with baxterR.

body box { type=ST_ssBox size=[.3 .3 .4 .02] color=[.55 .5 .4] fixed, contact, logical={ table } }
joint (table1 box) { from=<T t(0 0 .02) t(.3 0 .2)> type=JT_rigid }

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (box redBall) { from=<T t(0 0 .2) t(0 0 .02)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.5 .3 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 .55 .02)> type=JT_rigid }

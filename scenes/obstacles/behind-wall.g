Include='../robots/baxter.g'

# Obstacles: the ball behind a wall. Goal: (held redBall).
# Tests building a hook and pulling the ball around an obstacle: a fixed wall (.4 m wide, .15 m high)
# stands on the table between the robot and the red ball, which lies 8 cm behind it, 1.4 m in front of
# the base and about .31 m beyond baxterL's reach. The hook's shaft and tip lie apart on the left.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, reach over the wall
# and pull the ball out around the wall's end with stickTip (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.2 .35 .02)> type=JT_rigid }

body wall { type=ST_ssBox size=[.04 .4 .15 .01] color=[.6 .6 .7] fixed, contact }
joint (table1 wall) { from=<T t(0 0 .02) t(.08 .35 .075)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.5 .25 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 .5 .02)> type=JT_rigid }

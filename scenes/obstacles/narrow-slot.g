Include='../robots/baxter.g'

# Obstacles: the ball in a narrow slot. Goal: (held redBall).
# Tests building a hook and using it in an unusual orientation: the red ball lies in a 7 cm wide
# channel between two fixed blocks (.3 m long, 10 cm high), open towards the robot and away from it,
# 1.4 m in front of the base and about .31 m beyond baxterL's reach. The hook lying flat does not fit
# (its tip is .2 m wide); with the tip pointing down it enters the channel from above.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, lower the tip into the
# channel behind the ball and pull the ball out with stickTip (push on table1), grasp redBall with
# baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.2 .3 .02)> type=JT_rigid }

body slotLeft { type=ST_ssBox size=[.3 .1 .1 .01] color=[.6 .6 .7] fixed, contact }
joint (table1 slotLeft) { from=<T t(0 0 .02) t(.2 .385 .05)> type=JT_rigid }
body slotRight { type=ST_ssBox size=[.3 .1 .1 .01] color=[.6 .6 .7] fixed, contact }
joint (table1 slotRight) { from=<T t(0 0 .02) t(.2 .215 .05)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.5 .6 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 .8 .02)> type=JT_rigid }

Include='../robots/baxter.g'

# Creation: a broken hook, both pieces on the right. Goal: (held redBall).
# Tests that the side the pieces lie on picks the arm: shaft and tip lie on the right, within reach of
# baxterR only; the red ball lies 1.4 m in front of the base, slightly left, about .31 m beyond
# baxterL's reach (.38 m beyond baxterR's) and beyond the tip piece held alone.
# A good plan: grasp the shaft (stick) with baxterR, attach the tip's base to the end cap, pull the
# ball in with stickTip (push on table1), grasp redBall with baxterL.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.2 .2 .02)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.45 -.5 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 -.75 .02)> type=JT_rigid }

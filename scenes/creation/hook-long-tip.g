Include='../robots/baxter.g'

# Creation: a broken hook with a short shaft and a long tip. Goal: (held redBall).
# Tests other piece lengths: a .6 m shaft and a .3 m tip. The red ball lies 1.5 m in front of the base
# and .45 m to the left, about .4 m beyond baxterL's reach: beyond the tip held alone (.3 m), within
# reach of the joined hook.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, pull the ball in with
# stickTip (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 .45 .02)> type=JT_rigid }

# Shaft piece: a .56 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.56 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.28 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.55 .3 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .26 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.13 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.26 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 .6 .02)> type=JT_rigid }

Include='../robots/baxter.g'

# Creation: a broken hook with a long shaft and a short tip. Goal: (held redBall).
# Tests other piece lengths: a 1 m shaft and a .15 m tip. The red ball lies 1.65 m in front of the
# base, about .5 m beyond either gripper's reach: far beyond the tip held alone, within reach of the
# joined hook.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, pull the ball in with
# stickTip (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.45 .15 .02)> type=JT_rigid }

# Shaft piece: a .96 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.96 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.48 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.4 .35 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .11 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.055 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.11 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.65 .6 .02)> type=JT_rigid }

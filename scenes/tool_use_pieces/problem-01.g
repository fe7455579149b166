Include='../robots/baxter.g'

# Problem 01 with a hook built of pieces. Goal: (held redBall).
# RSS'18 problem 01 (scenes/tool_use/problem-01.g) with the L-shaped hook made of two attachable
# pieces that start attached: the shaft piece (a .76 m stick and an end cap) and the tip piece (a base
# cap and a .16 m pusher) hang together by a rigid joint whose `attached=` names the touching caps.
# Solvable with domains/tool_use.g (the attached pieces are partOf each other) and with
# domains/tool_creation.g (which may also break and re-attach them). The red ball lies 1.2 m in front
# of the base, about .2 m beyond baxterL's reach; the hook lies within reach of baxterR only.
# A good plan: grasp the hook (stick) with baxterR, perhaps hand it over to baxterL, bring the ball
# closer with stickTip (push or hitSlide on table1), then grasp redBall.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(0 .7 .02)> type=JT_rigid }

body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }

# The tip at right angles to the shaft's end, its base cap face to face with the end cap's side.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (shaftPiece tipPiece) { from=<T t(.387 .1125 0) d(90 0 0 1)> type=JT_rigid attached=[stickEnd tipBase] }

Include='../robots/baxter.g'

# Obstacles: the ball under a block. Goal: (held redBall).
# Tests building a hook that works in a low gap: a fixed bridge (a .4 x .5 m slab on two side legs)
# leaves 7 cm of clearance over the table; the red ball lies under its middle, 1.4 m in front of the
# base and about .31 m beyond baxterL's reach. The hand does not fit under the slab; the flat hook does.
# A good plan: grasp the shaft (stick) with baxterL, attach tipBase to stickEnd, slide the hook under
# the slab with the tip behind the ball and pull the ball out with stickTip (push on table1), grasp
# redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.2 .35 .02)> type=JT_rigid }

body bridge { type=ST_ssBox size=[.4 .5 .04 .01] color=[.6 .6 .7] fixed, contact }
shape bridgeLegLeft (bridge) { rel=<T t(0 .23 -.055)> type=ST_ssBox size=[.4 .04 .07 .01] color=[.6 .6 .7] contact }
shape bridgeLegRight (bridge) { rel=<T t(0 -.23 -.055)> type=ST_ssBox size=[.4 .04 .07 .01] color=[.6 .6 .7] contact }
joint (table1 bridge) { from=<T t(0 0 .02) t(.2 .35 .09)> type=JT_rigid }

# Shaft piece: a .76 m stick and, at its far end, a 4 cm cap where the tip may join.
body shaftPiece {}
shape stick (shaftPiece) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.76 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.5 -.05 .02)> type=JT_rigid }

# Tip piece: a 4 cm base cap (where it joins) and a .16 m pusher.
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 tipPiece) { from=<T t(0 0 .02) t(-.6 -.3 .02)> type=JT_rigid }

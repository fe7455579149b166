Include='../robots/baxter.g'

# Obstacles: a hook assembled the wrong way round. Goal: (held redBall).
# Tests break then re-attach: the tip starts attached at the shaft's near end, next to the handle, so
# the only pusher stays within about .33 m of the gripper; the red ball lies 1.5 m in front of the
# base, about .4 m beyond baxterL's reach. The shaft can only be grasped at its handle (the rest of
# it has no tag); both shaft caps carry the mating label `elbow`, so the tip may join either.
# A good plan: grasp the handle with baxterL, break the tip off (break nearCap tipBase), let it land
# on the table (place3 tipBase table1), attach it at the far end (attach stickEnd tipBase), pull the
# ball in with stickTip (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 .35 .02)> type=JT_rigid }

# Shaft piece (.8 m): a near cap, a .2 m handle, a .52 m untagged shaft and a far end cap.
body shaftPiece {}
shape nearCap (shaftPiece) { rel=<T t(-.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
shape handle (shaftPiece) { rel=<T t(-.26 0 0)> type=ST_ssBox size=[.2 .025 .04 .01] color=[.3 .3 .8] contact, logical={ object } }
shape shaft (shaftPiece) { rel=<T t(.1 0 0)> type=ST_ssBox size=[.52 .025 .04 .01] color=[.6 .4 .2] contact }
shape stickEnd (shaftPiece) { rel=<T t(.38 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ attachable } }
joint (table1 shaftPiece) { from=<T t(0 0 .02) t(-.45 .25 .02)> type=JT_rigid }

# Tip piece, attached at right angles to the near cap (pointing left).
body tipPiece {}
shape tipBase (tipPiece) { rel=<T t(-.08 0 0)> type=ST_ssBox size=[.04 .026 .04 .01] color=[.9 .7 .3] contact, mate=elbow, logical={ object, attachable } }
shape stickTip (tipPiece) { rel=<T t(.02 0 0)> type=ST_ssBox size=[.16 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (shaftPiece tipPiece) { from=<T t(-.387 .1125 0) d(90 0 0 1)> type=JT_rigid attached=[nearCap tipBase] }

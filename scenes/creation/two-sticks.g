Include='../robots/baxter.g'

# Creation: two short straight pieces joined end to end. Goal: (held redBall).
# Tests building a longer tool: the red ball lies 1.6 m in front of the base, about .5 m beyond the
# reach of either gripper, and each .4 m piece held alone falls at least 8 cm short of it (the
# grippers' reach bound plus the piece's diagonal); joined they reach .8 m. Mating labels: endA and
# baseB carry `joint`, so they are the only pair that may join; endB (`cap`) mates with nothing.
# A good plan: grasp stickA (shaftA) with baxterL, attach baseB to endA in line, pull the ball in
# with shaftB (push on table1), grasp redBall with baxterR.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.4 0 .02)> type=JT_rigid }

# stickA: a .36 m shaft and a 4 cm end cap.
body stickA {}
shape shaftA (stickA) { rel=<T t(-.02 0 0)> type=ST_ssBox size=[.36 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape endA (stickA) { rel=<T t(.18 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=joint, logical={ attachable } }
joint (table1 stickA) { from=<T t(0 0 .02) t(-.5 .35 .02)> type=JT_rigid }

# stickB: a 4 cm base cap, a .32 m pushing shaft and a 4 cm end cap.
body stickB {}
shape baseB (stickB) { rel=<T t(-.18 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=joint, logical={ object, attachable } }
shape shaftB (stickB) { rel=<T t(0 0 0)> type=ST_ssBox size=[.32 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
shape endB (stickB) { rel=<T t(.18 0 0)> type=ST_ssBox size=[.04 .025 .04 .01] color=[.9 .7 .3] contact, mate=cap, logical={ attachable } }
joint (table1 stickB) { from=<T t(0 0 .02) t(-.25 -.2 .02)> type=JT_rigid }

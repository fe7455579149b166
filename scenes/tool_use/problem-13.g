Include='../robots/baxter.g'

# Problem 13: an obstacle in the way. Goal: (held redBall).
# The red ball itself is within reach, but an L-shaped block (a .5 m high board standing on a foot
# plate, movable) stands between the robot and the ball. A good plan: grasp the block, place it aside
# (or slide it away), then grasp redBall; reaching over the board is possible but awkward.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(-.2 0 .02)> type=JT_rigid }

# Board 4 cm thick, .5 m wide, .5 m high; the foot plate reaches .2 m towards the robot.
body block { type=ST_ssBox size=[.04 .5 .5 .01] color=[.7 .5 .3] contact, logical={ object } }
shape blockFoot (block) { rel=<T t(-.12 0 -.24)> type=ST_ssBox size=[.2 .5 .02 .005] color=[.7 .5 .3] contact }
joint (table1 block) { from=<T t(0 0 .02) t(-.4 0 .25)> type=JT_rigid }

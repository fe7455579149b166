Include='../robots/baxter.g'

# Problem 04: a straight stick and a side wall. Goal: (held redBall).
# The red ball lies 1.5 m in front of the base, about .42 m out of reach; stick1 lies within reach
# of baxterR; a .4 m high wall runs along the table's left side at y = .9. A good plan: grasp stick1
# (maybe hand it over), push or hit the ball towards the robot (push / hitSlide on table1, possibly
# sliding it along wall1), then grasp redBall with the free gripper.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 0 .02)> type=JT_rigid }

body stick1 { type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 stick1) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }

# Wall: 2 m long, .4 m high, 5 cm thick (size before the 90 deg turn about x), with a foot plate
# lying on the table on its outer side.
body wall1 { type=ST_ssBox size=[2. .4 .05 .01] color=[.6 .6 .7] fixed, contact, logical={ wall, table } }
shape wall1Foot (wall1) { rel=<T t(0 -.19 -.1)> type=ST_ssBox size=[2. .02 .15 .005] color=[.6 .6 .7] contact }
joint (table1 wall1) { from=<T t(0 0 .02) t(0 .9 .2) d(90 1 0 0)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 14: as problem 03, but the paper has a handle. Goal: (held redBall).
# The red ball lies about .42 m out of reach; the stick is within reach of baxterR, the paper's
# handle within reach of baxterL. A good plan: grasp the stick, push or hit the ball onto the far end
# of the paper, pull the paper in by paperHandle (graspSlide), grasp redBall.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.3 0 .02)> type=JT_rigid }

body stick { type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 stick) { from=<T t(0 0 .02) t(-.3 -.7 .02)> type=JT_rigid }

body paper { type=ST_ssBox size=[1. .2 .004 .001] color=[.9 .9 .85] contact, logical={ object, table } }
# Handle: a 20 cm post standing on the paper's near end.
shape paperHandle (paper) { rel=<T t(-.45 0 .102)> type=ST_ssBox size=[.04 .04 .2 .01] color=[.3 .3 .8] contact, logical={ object } }
joint (table1 paper) { from=<T t(0 0 .02) t(-.2 .7 .002)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 07: sequential tool use with two hooks. Goal: (held redBall).
# The red ball lies 1.45 m in front of the base, far beyond the grippers and the short hook; the long
# hook lies crosswise in front of it, about 9 cm beyond direct reach; the short hook lies within reach
# of baxterR. A good plan: grasp the short hook (stick2), pull the long hook in with stickTip2, grasp
# the long hook (stick), pull the ball in with stickTip, grasp redBall.
# Both hooks sit closer than in RSS'18, to fit our Baxter's reach: the short hook's tip reaches about
# .81 m (world x), the long one's about 1.16 m.

body redBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(.25 0 .02)> type=JT_rigid }

# Long hook, shaft along y, its tip pointing away from the robot at y = -.4.
body nostick {}
shape stick (nostick) { rel=<T t(0 0 0)> type=ST_ssBox size=[.8 .025 .04 .01] color=[.6 .4 .2] contact, logical={ object } }
shape stickTip (nostick) { rel=<T t(.4 .1 0) d(90 0 0 1)> type=ST_ssBox size=[.2 .026 .04 .01] color=[.6 .4 .2] contact, logical={ object, pusher } }
joint (table1 nostick) { from=<T t(0 0 .02) t(-.06 0 .02) d(-90 0 0 1)> type=JT_rigid }

# Short hook: a .4 m shaft with a .2 m tip.
body nostick2 {}
shape stick2 (nostick2) { rel=<T t(0 0 0)> type=ST_ssBox size=[.4 .025 .04 .01] color=[.5 .35 .15] contact, logical={ object } }
shape stickTip2 (nostick2) { rel=<T t(.2 .1 0) d(90 0 0 1)> type=ST_ssBox size=[.2 .026 .04 .01] color=[.5 .35 .15] contact, logical={ object, pusher } }
joint (table1 nostick2) { from=<T t(0 0 .02) t(-.35 -.65 .02)> type=JT_rigid }

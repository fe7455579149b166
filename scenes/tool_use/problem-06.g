Include='../robots/baxter.g'

# Problem 06: as problem 05, but the ball is farther and the only tool is a small box.
# Goal: (on blueBall bucket). The blue ball lies about 2 cm beyond baxterL's grasp and the bucket far
# out of reach; the box lies within reach of both arms. A good plan knocks the ball into reach with
# the box (handed to baxterL, or thrown at the ball), then grasps and throws it onto the bucket: five
# or six actions. A ball struck into a slide cannot end on the bucket (4 cm above the table), and
# the 4 cm box held by baxterL falls a few millimetres short of touching the ball.

body blueBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[0 0 1] contact, logical={ object } }
joint (table1 blueBall) { from=<T t(0 0 .02) t(-.1 .5 .02)> type=JT_rigid }

body box { type=ST_ssBox size=[.04 .04 .04 .005] color=[.8 .6 .2] contact, logical={ object } }
joint (table1 box) { from=<T t(0 0 .02) t(-.5 -.5 .02)> type=JT_rigid }

body bucket { type=ST_ssBox size=[.3 .3 .04 .01] color=[.2 .6 .2] fixed, contact, logical={ table } }
joint (table1 bucket) { from=<T t(0 0 .02) t(.5 -.8 .02)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 06: as problem 05, but the ball is farther and the only tool is a small box.
# Goal: (on blueBall bucket). The blue ball is about 8 cm beyond baxterL's reach and the bucket far
# out of reach; the box lies within reach of baxterR. A good plan: grasp the box and throw it at the
# ball so that the ball slides onto the bucket (throw, hitSlideAndSit, place3), or knock the ball
# into reach first, then grasp and throw it.

body blueBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[0 0 1] contact, logical={ object } }
joint (table1 blueBall) { from=<T t(0 0 .02) t(-.1 .5 .02)> type=JT_rigid }

body box { type=ST_ssBox size=[.04 .04 .04 .005] color=[.8 .6 .2] contact, logical={ object } }
joint (table1 box) { from=<T t(0 0 .02) t(-.5 -.5 .02)> type=JT_rigid }

body bucket { type=ST_ssBox size=[.3 .3 .04 .01] color=[.2 .6 .2] fixed, contact, logical={ table } }
joint (table1 bucket) { from=<T t(0 0 .02) t(.5 -.8 .02)> type=JT_rigid }

Include='../robots/baxter.g'

# Problem 06: as problem 05, but the ball is farther and the only tool is a box (10 cm, as the
# reference's). Goal: (on blueBall bucket). The blue ball lies about 2 cm beyond baxterL's grasp and
# the bucket far out of reach; the box lies within reach of baxterR. A good plan hands the box to
# baxterL, knocks the ball with it into a slide towards baxterR, which grasps the ball and throws it
# onto the bucket: (grasp baxterR box) (handover baxterR box baxterL) (hitSlide box blueBall table1)
# (grasp baxterR blueBall) (throw baxterR blueBall) (place3 blueBall bucket), six actions. The shorter
# plans tried fail: a ball struck into a slide cannot end on the bucket (4 cm above the table); one
# struck straight into the 0.8 s flight onto it would leave steeper than 60 degrees, from a blow below
# its centre that the table leaves no room for; baxterL reaching across its body for the box meets
# its own torso.

body blueBall { type=ST_ssBox size=[.04 .04 .04 .02] color=[0 0 1] contact, logical={ object } }
joint (table1 blueBall) { from=<T t(0 0 .02) t(-.1 .5 .02)> type=JT_rigid }

body box { type=ST_ssBox size=[.1 .1 .1 .005] color=[.8 .6 .2] contact, logical={ object } }
joint (table1 box) { from=<T t(0 0 .02) t(-.5 -.5 .05)> type=JT_rigid }

body bucket { type=ST_ssBox size=[.3 .3 .04 .01] color=[.2 .6 .2] fixed, contact, logical={ table } }
joint (table1 bucket) { from=<T t(0 0 .02) t(.5 -.8 .02)> type=JT_rigid }

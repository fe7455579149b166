# Tool use with physics: the RSS'18 action set (Toussaint et al. 2018) in our own words.
#
# Facts:    (grasped G X)  gripper G holds the shape X it closed on
#           (holds G X)    G holds X, X being the grasped shape or a part of the same tool (derived)
#           (held X)       some gripper holds X (derived)
#           (on X T)       X rests on support T;   (animate X) X moves freely and has to land
# Geometry: geo(...) literals name the canonical skeleton symbols (lgp_cli/lang/vocabulary.py);
#           geo(sym ...)=d starts d phases after the action's keyframe.
#
# Unlike RSS'18, `held` is derived from `grasped` after every step, so an object that was placed
# or thrown can be grasped (and held) again.

FOL_World { hasWait=false gamma=1. stepCost=1. timeCost=0. }

## keywords
QUIT, WAIT, ANY, INFEASIBLE, Terminate

## decisions that learned (INFEASIBLE ...) facts name before their rules do
place, place3

## geometric tag and symbols
geo
stable, stableOn, dynamic, dynamicOn, touch, inside, above, impulse, onSurface, touchWhile, overlap

## predicates (scene tags and derived facts)
gripper, object, table, pusher, wall
busy, grasped, holds, held, animate, on, partOf

## constants the goals name
redBall, blueBall, bucket

START_STATE { }

## world rules: who holds what, recomputed after every decision
Rule { G, X, { (grasped G X) } { (holds G X) } }
Rule { G, X, Y, { (holds G X) (partOf X Y) } { (holds G Y) } }
Rule { G, X, { (holds G X) } { (held X) } }

## goals
Rule { { (held redBall) } { (QUIT) } }
Rule { { (on blueBall bucket) } { (QUIT) } }

## grasp: close gripper G on object X (resting, or caught in flight)
DecisionRule grasp {
  G, X
  { (gripper G) (object X) (busy G)! (held X)! (INFEASIBLE grasp G X)! }
  { (grasped G X) (busy G) (on X ANY)! (animate X)!
    (INFEASIBLE place ANY X ANY)! block(INFEASIBLE place ANY X ANY)
    geo(inside G X) geo(stable G X) }
}

## handover: object X goes from gripper G to gripper H
DecisionRule handover {
  G, X, H
  { (gripper G) (grasped G X) (gripper H) (busy H)! (INFEASIBLE handover G X H)! }
  { (grasped G X)! (busy G)! (grasped H X) (busy H) (holds ANY ANY)! (held ANY)!
    (INFEASIBLE place ANY X ANY)! block(INFEASIBLE place ANY X ANY)
    geo(inside H X) geo(stable H X) }
}

## place: gripper G puts X down on support T
DecisionRule place {
  G, X, T
  { (gripper G) (grasped G X) (table T) (held T)! (INFEASIBLE place G X T)! }
  { (grasped G X)! (busy G)! (holds ANY ANY)! (held ANY)! (on X T)
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    geo(above X T) geo(stableOn T X) }
}

## place3: a freely moving X comes to rest on support T (landing after a throw or hit)
DecisionRule place3 {
  X, T
  { (animate X) (object X) (held X)! (table T) (held T)! (INFEASIBLE place3 X T)! }
  { (animate X)! (on X ANY)! (on X T)
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    geo(above X T) geo(stableOn T X) }
}

## throw: gripper G releases X in motion; X flies under gravity
DecisionRule throw {
  G, X
  { (gripper G) (grasped G X) (object X) }
  { (grasped G X)! (busy G)! (holds ANY ANY)! (held ANY)! (animate X)
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    (INFEASIBLE place3 X ANY)! block(INFEASIBLE place3 X ANY)
    geo(dynamic X) }
}

## hit: a held tool B strikes X, which flies off
DecisionRule hit {
  B, X
  { (held B) (object B) (object X) (held X)! (partOf B X)! (partOf X B)! }
  { (animate X) (on X ANY)!
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    (INFEASIBLE place3 X ANY)! block(INFEASIBLE place3 X ANY)
    geo(touch B X) geo(impulse B X) geo(dynamic X) }
}

## hitSlide: a held tool B strikes X, which slides on the table T
DecisionRule hitSlide {
  B, X, T
  { (held B) (object B) (object X) (table T) (on X T) (held X)! (partOf B X)! (partOf X B)! }
  { (animate X) (on X ANY)!
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    (INFEASIBLE place3 X ANY)! block(INFEASIBLE place3 X ANY)
    geo(touch B X) geo(impulse B X) geo(dynamicOn T X) }
}

## hitSlideAndSit: a flying (thrown) tool B strikes X; both slide on the table T
DecisionRule hitSlideAndSit {
  B, X, T
  { (animate B) (object B) (held B)! (object X) (table T) (on X T) (held X)! (partOf B X)! (partOf X B)! }
  { (animate X) (on X ANY)!
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    (INFEASIBLE place3 X ANY)! (INFEASIBLE place3 B ANY)! block(INFEASIBLE place3 X ANY) block(INFEASIBLE place3 B ANY)
    geo(touch B X) geo(impulse B X) geo(dynamicOn T X) geo(dynamicOn T B)=1 }
}

## push: a held pusher P moves X over the table T; X keeps its pose relative to P, then rests
DecisionRule push {
  P, X, T
  { (held P) (pusher P) (object X) (table T) (on X T) (held X)! (partOf P X)! }
  { (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    geo(touch P X) geo(stable P X) geo(onSurface T X) geo(stableOn T X)=1 }
}

## graspSlide: gripper G takes X and slides it over the table T without lifting it
DecisionRule graspSlide {
  G, X, T
  { (gripper G) (object X) (table T) (on X T) (busy G)! (held X)! (INFEASIBLE graspSlide G X T)! }
  { (grasped G X) (busy G) (on X ANY)!
    (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    (INFEASIBLE place ANY X ANY)! block(INFEASIBLE place ANY X ANY)
    geo(inside G X) geo(stable G X) geo(onSurface T X) }
}

## slideAlong: a held tool A pushes X along the wall W, X staying on its table T
DecisionRule slideAlong {
  A, X, W, T
  { (held A) (object X) (wall W) (on X T) (table T) (held X)! (partOf A X)! }
  { (INFEASIBLE grasp ANY X)! block(INFEASIBLE grasp ANY X)
    geo(touch A X) geo(stable A X) geo(onSurface T X) geo(touchWhile W X) }
}

# Tool creation: the tool-use actions plus `attach` and `break`, so the robot can join pieces into
# a longer stick or a hook, or take a tool apart (DESIGN section 5).
#
# Shapes tagged `attachable` are the regions where pieces may join. (attached X Y) says the regions
# X and Y are fixed to each other; a world rule turns it into partOf both ways, so holding one piece
# holds the whole tool and any of its pushers can act as the tool's tip.

Include='tool_use.g'

attachable, attached

## attached pieces form one rigid tool
Rule { X, Y, { (attached X Y) } { (attached Y X) (partOf X Y) (partOf Y X) } }

## attach: gripper G holds X; region Y of a free piece is brought to touch X and fixed to it
DecisionRule attach {
  X, Y, G
  { (gripper G) (holds G X) (attachable X) (attachable Y) (object Y) (held Y)! (partOf X Y)!
    (INFEASIBLE attach X Y G)! }
  { (attached X Y) (on Y ANY)! (animate Y)!
    (INFEASIBLE grasp ANY Y)! block(INFEASIBLE grasp ANY Y)
    geo(touch X Y) geo(overlap X Y) geo(stable X Y) }
}

## break: gripper G holds X; the attached piece Y comes off without force and falls free
DecisionRule break {
  X, Y, G
  { (gripper G) (holds G X) (attached X Y) }
  { (attached X Y)! (attached Y X)! (partOf X Y)! (partOf Y X)! (holds ANY ANY)! (held ANY)! (animate Y)
    (INFEASIBLE grasp ANY Y)! block(INFEASIBLE grasp ANY Y)
    geo(dynamic Y) }
}

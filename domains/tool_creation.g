# Tool creation: the tool-use actions plus `attach` and `break`, so the robot can join pieces into
# a longer stick or a hook, or take a tool apart (DESIGN section 5).
#
# Shapes tagged `attachable` are the regions where pieces may join. (mates X Y) (from the scene) says
# regions X and Y belong to different pieces and carry the same mating label (or none), so an attach
# may join them. (attached X Y) says the regions X and Y are fixed to each other (a scene may declare
# it at the start); a world rule turns it into partOf both ways, so holding one piece holds the whole
# tool and any of its pushers can act as the tool's tip.
# (inHand G X): G grasps X's own piece, not a piece attached to it; on a break that side stays in hand.
# A new or broken tool is a different tool: attach and break forget what the search learned about
# pushing, hitting, throwing and placing (block(...) ends learned INFEASIBLE facts at this decision).

Include='tool_use.g'

## attach quality ("Attach 2.0"): weight of the cost on the regions' offset across their contact plane
Weights { overlap=100 }

attachable, attached, mates, inHand

## attached pieces form one rigid tool
Rule { X, Y, { (attached X Y) } { (attached Y X) (partOf X Y) (partOf Y X) } }

## which piece the gripper itself grasps: the grasped shape and its piece, not across attachments
Rule { G, X, { (grasped G X) } { (inHand G X) } }
Rule { G, X, Y, { (inHand G X) (partOf X Y) (attached X Y)! } { (inHand G Y) } }
Rule { G, X, { (inHand G X) (busy G)! } { (inHand G X)! } }

## attach: gripper G holds X; region Y of a free piece is brought to touch X and fixed to it
DecisionRule attach {
  X, Y, G
  { (gripper G) (holds G X) (mates X Y) (held Y)! (partOf X Y)!
    (INFEASIBLE attach X Y G)! }
  { (attached X Y) (on Y ANY)! (animate Y)!
    (INFEASIBLE grasp ANY Y)! block(INFEASIBLE grasp ANY Y)
    (INFEASIBLE push ANY ANY ANY)! (INFEASIBLE hit ANY ANY)! (INFEASIBLE hitSlide ANY ANY ANY)!
    (INFEASIBLE hitSlideAndSit ANY ANY ANY)! (INFEASIBLE slideAlong ANY ANY ANY ANY)! (INFEASIBLE throw ANY ANY)!
    block(INFEASIBLE push ANY ANY ANY) block(INFEASIBLE hit ANY ANY) block(INFEASIBLE hitSlide ANY ANY ANY)
    block(INFEASIBLE hitSlideAndSit ANY ANY ANY) block(INFEASIBLE slideAlong ANY ANY ANY ANY)
    block(INFEASIBLE throw ANY ANY)
    (INFEASIBLE place ANY ANY ANY)! block(INFEASIBLE place ANY ANY ANY)
    geo(touch X Y) geo(overlap X Y) geo(stable X Y) }
}

## a piece that moved (the lesson about grasping it ends) may now be attached where an attach failed
Rule { Y, { block(INFEASIBLE grasp ANY Y) } { (INFEASIBLE attach ANY Y ANY)! block(INFEASIBLE attach ANY Y ANY) } }

## break: gripper G holds X's piece; the attached piece Y comes off without force and falls free
DecisionRule break {
  X, Y, G
  { (gripper G) (inHand G X) (attached X Y) }
  { (attached X Y)! (attached Y X)! (partOf X Y)! (partOf Y X)! (holds ANY ANY)! (held ANY)! (animate Y)
    (INFEASIBLE grasp ANY Y)! block(INFEASIBLE grasp ANY Y)
    (INFEASIBLE push ANY ANY ANY)! (INFEASIBLE hit ANY ANY)! (INFEASIBLE hitSlide ANY ANY ANY)!
    (INFEASIBLE hitSlideAndSit ANY ANY ANY)! (INFEASIBLE slideAlong ANY ANY ANY ANY)! (INFEASIBLE throw ANY ANY)!
    block(INFEASIBLE push ANY ANY ANY) block(INFEASIBLE hit ANY ANY) block(INFEASIBLE hitSlide ANY ANY ANY)
    block(INFEASIBLE hitSlideAndSit ANY ANY ANY) block(INFEASIBLE slideAlong ANY ANY ANY ANY)
    block(INFEASIBLE throw ANY ANY)
    (INFEASIBLE place ANY ANY ANY)! block(INFEASIBLE place ANY ANY ANY)
    (INFEASIBLE place3 Y ANY)! block(INFEASIBLE place3 Y ANY)
    geo(dynamic Y) }
}

# Baxter (example-robot-data URDF) and the table: the shared setup every tool_use problem includes.
# The loader expands `robot` from the URDF: one frame per URDF link, one joint per URDF joint
# (same names), with the root link `base` at X. Base 1.0 m above the floor, 0.28 m above the table top.

robot baxter { urdf='package://example-robot-data/robots/baxter_description/urdf/baxter.urdf' X=<T t(-.4 0 1.0)> }

# Home posture of the arms (left mirrors right); these joints are the robot's DOFs.
Edit right_s0 { q=.08 robot }
Edit right_s1 { q=-1. robot }
Edit right_e0 { q=1.17 robot }
Edit right_e1 { q=1.94 robot }
Edit right_w0 { q=-.67 robot }
Edit right_w1 { q=1.02 robot }
Edit right_w2 { q=.5 robot }
Edit left_s0 { q=-.08 robot }
Edit left_s1 { q=-1. robot }
Edit left_e0 { q=-1.17 robot }
Edit left_e1 { q=1.94 robot }
Edit left_w0 { q=.67 robot }
Edit left_w1 { q=1.02 robot }
Edit left_w2 { q=-.5 robot }

# Head and fingers do not move. The fingers are frozen fully open (the URDF limit, 20.8 mm each;
# limits=[v v] leaves no room to move, so the loader makes the joint rigid at v):
# the tip pads are then 48 mm apart (6.5 mm at q=0), wide enough for the 40 mm objects of the problems.
Edit head_pan { type=rigid }
Edit r_gripper_l_finger_joint { limits=[.020833 .020833] }
Edit r_gripper_r_finger_joint { limits=[-.020833 -.020833] }
Edit l_gripper_l_finger_joint { limits=[.020833 .020833] }
Edit l_gripper_r_finger_joint { limits=[-.020833 -.020833] }

# Gripper points, measured with yourdfpy: the URDF's right_gripper/left_gripper link lies in the plane
# of the fingertip link origins, midway between them; its z axis points along the fingers, out of the
# hand, and the fingers close along its y axis. The tip pads (cylinders r 8 mm, 37 mm long) are centred
# 15 mm back along z, so the gripper point sits at t(0 0 -.015) from that link, between the pads.
shape baxterR (right_gripper) { rel=<T t(0 0 -.015)> type=marker size=[.05] logical={ gripper } }
shape baxterL (left_gripper) { rel=<T t(0 0 -.015)> type=marker size=[.05] logical={ gripper } }

# Table: 2 x 3 m, top surface at z = .72. Flags are separated by commas: words side by side on one
# line (`fixed contact`) would be read as the keys of a single node.
body table1 { type=ssBox X=<T t(.8 0 .7)> size=[2. 3. .04 .02] color=[.3 .3 .3] fixed, contact, logical={ table } }

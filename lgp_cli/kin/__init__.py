"""The world: kinematic trees with batched forward kinematics and Jacobians, coal geometry.

`model` compiles a frame tree, `fk.forward` evaluates it for many slices at once, `switch` re-parents
frames per mode, `shapes`/`distance`/`pairs` give signed distances and collision pairs, `world` bundles
them for one scene. This layer imports only `lgp_cli.lang` and `lgp_cli.errors`.
"""

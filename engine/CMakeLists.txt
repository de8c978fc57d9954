# engine modules, in dependency order: each may use only those listed above it
add_subdirectory(common)   # errors, asset lookup, geometry helpers
add_subdirectory(scene)    # bin, walls, blocks, plate; json; generators
add_subdirectory(robot)    # urdf kinematic tree, fk, jacobian, ik
add_subdirectory(sim)      # bullet world built from a scene and a robot

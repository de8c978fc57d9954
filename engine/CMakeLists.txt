# engine modules, in dependency order: each may use only those listed above it
add_subdirectory(common)   # errors, asset lookup, geometry helpers, png files
add_subdirectory(distributed) # one process or mpirun's ranks: gather, all-ok, broadcast; uses only common
add_subdirectory(scene)    # bin, walls, blocks, plate; json; generators
add_subdirectory(robot)    # urdf kinematic tree, fk, jacobian, ik
add_subdirectory(sim)      # bullet world built from a scene and a robot
add_subdirectory(plot)     # line and error-bar charts as png (plplot)
add_subdirectory(render)   # opengl 3.3 core renderer, headless egl, cameras, meshes
add_subdirectory(perception) # depth -> binary object and bin images (opencv)
add_subdirectory(motion)   # ompl planning, collision checking, cartesian lines, trajectories
add_subdirectory(execute)  # the panda run in physics: joint motors, a force-limited hand, friction grasps, watched failures
add_subdirectory(push)     # the push action on a grid, executed in bullet, with validity checks
add_subdirectory(teleop)   # jogs, gripper, grasp and release, manual pushes in bullet
add_subdirectory(rl)       # ppo with cnn and mlp policies (libtorch), trained over mpi ranks too; uses common and distributed
add_subdirectory(pddl)     # pddl parser, grounding, axioms, heuristic search; uses only common
add_subdirectory(tamp)     # pddlstream-style solver for bin picking; uses pddl and motion
add_subdirectory(pusher)   # the pusher: push env (solver reward), learned / random / heuristic pushers, episodes
add_subdirectory(hybrid)   # the hybrid planner: solve, push until solvable, execute the plan in bullet
add_subdirectory(record)   # demo recording to ros 1 bags (librosbag) and deterministic replay
add_subdirectory(ros)      # ros 1: the bridge to a robot and the simulated robot and camera (optional)

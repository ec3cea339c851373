# Robot 3 stands between robot 2 and robot 2's friend (robot 1) in a column: robot 2's view of
# robot 1's marker is blocked by robot 3's marker.
name: occlusion-column
robot_model: ../../../models/pioneer2dx/pioneer2dx.yaml
robots:
  list:
    - {id: 1, pose: {x: 0.0, y: 0.0}}
    - {id: 3, pose: {x: -0.7, y: 0.0}}
    - {id: 2, pose: {x: -1.4, y: 0.0}}
formation: {initial: column}
duration: {max_sim_s: 0.5}

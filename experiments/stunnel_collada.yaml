# S Tunnel from COLLADA: the Parasol S Tunnel as a .dae (envs/STunnel_env.dae, read through Assimp), an ellipsoid 1.1 x the passage's width squeezing down it
name: stunnel_collada
seed: 1
workspace: {min: [-3.5, -2.9, -7.2], max: [3.5, 2.15, 7.2]}
obstacles:
  # 56 triangles; Parasol Lab, BSD-3-Clause (envs/README.md, envs/LICENSE-open-ppl-env). Made
  # from envs/STunnel_env.obj by scripts/mesh_to_collada_gltf.py.
  - mesh: envs/STunnel_env.dae
robot:
  shape:
    mesh: benchmark/robots/stunnel_ellipsoid.obj
  start: [0, 0, 6]
  goal: [0, 0, -6]
output:
  frames_every: 20

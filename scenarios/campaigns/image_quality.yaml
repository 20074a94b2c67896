# How often the servo on pregrasp converges through a poor camera: read and
# shot noise, JPEG transport, dim or bright light, motion blur (ArUco).
# reemvs sweep scenarios/campaigns/image_quality.yaml --out campaigns/image_quality --jobs 2
# reemvs report campaigns/image_quality
name: image_quality
base: ../pregrasp.yaml
seed: 17
draws: 40
run_timeout_s: 600
set:
  camera.blur_subframes: 4
factors:
  camera.noise.read_std_dn: {uniform: [0, 40]}
  camera.noise.gain_e_per_dn: {uniform: [2, 50]}
  camera.noise.jpeg_quality: {choice: [0, 90, 50, 30, 10]}
  lighting.scale: {uniform: [0.1, 3]}
  lighting.ambient_scale: {uniform: [0.1, 1.5]}
  camera.exposure_s: {uniform: [0, 0.039]}

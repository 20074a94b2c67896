# A converged hand that the 2013 stop rule never lets stop (harder-world issue,
# failure 5): pregrasp through the noisiest camera of the image_quality
# campaign (its draw 0017: dim light at 0.15 of the model's, read noise 38.5 DN,
# 38.5 electrons per DN, JPEG quality 10, a 17 ms exposure with motion blur).
# One image's pose of the hand relative to the goal is off by 5-10 mm and
# 2-4 deg: the 2013 rule, each cycle's error below 2 mm / 0.01 rad for 0.5 s,
# does not hold although the hand is within 2-4 mm of its goal in truth, and
# the run times out:
#   reemvs run scenarios/noisy_camera.yaml --set stop.filter=none
# The stop rule of this file judges the error's moving mean over the shortest
# window (1, 2, 4 or 8 s) that resolves it to the threshold (stop.filter:
# moving_mean, scenarios/reference.yaml) and stops the run as converged.
name: noisy_camera
initial_q:
  head_1: -0.50
  head_2: 0.77
camera:
  exposure_s: 0.0169
  blur_subframes: 4
  noise:
    read_std_dn: 38.5
    gain_e_per_dn: 38.5
    jpeg_quality: 10
lighting:
  scale: 0.15
  ambient_scale: 0.61
stop:
  duration_s: 40
  filter: moving_mean
# The 2013 hand marker and controller otherwise, as pregrasp.
perception:
  hand_markers: plate
robust:
  object_memory: false
  hand_memory: false
  acquisition: false

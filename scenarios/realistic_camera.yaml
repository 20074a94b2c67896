# pregrasp (the 2013 controller and hand marker) seen through a camera that
# behaves like a real one with numbers close to a 2012 VGA robot
# head camera; none was measured on REEM:
#  - sensor: a 656 x 492 CCD of the Sony ICX424 class (REEM's resolution) at
#    moderate gain for indoor light: about 25 electrons per 8-bit DN (full
#    well ~25,000 e- over 255 DN at 0 dB, less 12 dB of gain), read noise ~1
#    DN; at mid-grey that is 2.3 DN of shot noise;
#  - colour filter: a single-chip colour camera (REEM's Stingray F033C is
#    one) samples one colour per pixel through a Bayer filter; the noise falls
#    on those samples and the driver demosaics (bilinear, ROS image_proc's
#    default) before JPEG; the tile's order (rggb here) is not known for
#    REEM's camera and does not change the statistics;
#  - transport: JPEG at quality 80 (ROS compressed_image_transport's default);
#  - lens: barrel distortion of a short S-mount lens for a 56 deg field
#    (k1 -0.25, k2 0.08, small tangential terms);
#  - calibration: the residuals of a good checkerboard calibration: focal
#    length 0.5 % long, principal point (2, -1.5) px off, k1 0.01 off;
#  - mounting: the head camera 2-3 mm and 0.3 deg off the kinematic model.
name: realistic_camera
initial_q:
  head_1: -0.50
  head_2: 0.77
camera:
  distortion: [-0.25, 0.08, 0.001, -0.0005, 0]
  noise:
    read_std_dn: 1.0
    gain_e_per_dn: 25
    jpeg_quality: 80
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
perception:
  hand_markers: plate
  calibration:
    focal_scale: 1.005
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
robust:
  object_memory: false
  hand_memory: false
  acquisition: false
stop:
  duration_s: 40

%YAML:1.0
# RSMS virtual installation: an AW139-like main-rotor hub seen by the stereo pair on the beanie.
# Ground-side data (simulation/), read by simulation/virtual_installation.cpp. Why these numbers:
# simulation/docs/README.md. Frames and names: ARCHITECTURE §1 (hub frame F: origin at the centre of the
# elastomeric bearing, X_f towards the blade tip, Z_f normal to the hub towards the ground, Y_f = Z_f x X_f).
# All lengths in millimetres unless the key says otherwise.

# --- Cameras: two identical 640x480 smart cameras, 1/3" VGA sensor (7.4 um square pixels, 4.74 x 3.55 mm,
# the pixel of the common industrial VGA CCDs) behind 4.5 mm lenses: f = 4.5 mm / 7.4 um = 608.1 px,
# field of view 55.5 x 43.0 deg.
image_width: 640
image_height: 480
focal_length_mm: 4.5
pixel_pitch_um: 7.4
# Principal point = image centre ((w-1)/2, (h-1)/2 with the origin at the top-left pixel centre) plus this
# offset in pixels (a real lens is never centred on the sensor).
principal_point_offset_px_left: [3.2, -2.1]
principal_point_offset_px_right: [-1.8, 2.6]
# OpenCV 5-term distortion k1 k2 p1 p2 k3 of a wide 4.5 mm S-mount lens: barrel, about 8 % at the image
# corners (r = 0.66 in normalised units; about 32 px there), small decentring.
distortion_left: [-0.24, 0.11, 0.0006, -0.0004, -0.02]
distortion_right: [-0.23, 0.10, -0.0005, 0.0007, -0.02]

# --- Stereo pair on the beanie (the hat-shaped fairing on top of the hub), inboard of and above the target,
# looking outboard and down at it. The rig centre (midpoint between the two optical centres) is 88 mm inboard
# of the target centre and 74 mm above it: 115 mm from the target centre, 40 deg below the hub plane, in the
# vertical plane of the blade axis (so pitch, a rotation about X_f, swings the target sideways in front of the
# pair instead of turning it edge-on). The two cameras are 200 mm apart along Y_f (across the blade),
# 152 mm each from the target centre, converging on it (41 deg between the two lines of sight). Both optical
# axes pass through the aim point. The left camera sits at -baseline/2 along baseline_direction_hub, the right
# one at +baseline/2. Why these distances: simulation/docs/README.md.
rig_centre_hub_mm: [-38.1, 0.0, -103.9]
aim_point_hub_mm: [50.0, 0.0, -30.0]
baseline_direction_hub: [0.0, 1.0, 0.0]
baseline_mm: 200.0
# Mounting of each camera: image x runs along image_right_sign * baseline_direction_hub (projected
# perpendicular to the optical axis), then the camera is rolled by image_roll_deg_* about its optical axis.
# The rolls are set at installation so that the target appears in each image leaning the way the paper's
# splitting-line matcher needs it (left image: E is the leftmost disk; right image: H is, as in the paper's
# §3.2); docs/README.md gives the tolerance. 180 deg more mounts a camera upside down, image_right_sign -1
# mirrors it: used to test that nothing is hard-coded in the matcher.
image_roll_deg_left: -28.5
image_roll_deg_right: 12.0
image_right_sign: 1.0

# --- Target on the top face of the tension link, at zero blade angles. Disk (row r, column c) sits at
#   centre + (r - 1.5) * L1 * row_direction + (c - 0.5) * L1 * column_direction
# (r = 0: the E/F row; c = 0: the E column). The E/F row is the outboard one; the E column is on the -Y_f
# side. The target centre is 50 mm outboard of the bearing centre on the upper face of the tension link,
# 30 mm above the bearing axis (Z_f = -30): close to the bearing, so that lag and flap move it little and the
# pair can sit close to it.
target_centre_hub_mm: [50.0, 0.0, -30.0]
target_row_direction_hub: [-1.0, 0.0, 0.0]
target_column_direction_hub: [0.0, 1.0, 0.0]

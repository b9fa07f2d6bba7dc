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

# --- Stereo pair under the rim of the beanie: 122 mm above and 39 mm inboard of the bearing centre, the
# two cameras 170 mm apart along Y_f, looking outboard and down at 62 deg from the hub normal; 150 mm from
# the rig centre to the aim point, 183 mm from each camera to the target centre. The rig centre is the midpoint between the two optical centres; both
# optical axes pass through the aim point (this sets the convergence). The left camera sits at
# -baseline/2 along baseline_direction_hub, the right one at +baseline/2.
rig_centre_hub_mm: [-39.4, 0.0, -122.4]
aim_point_hub_mm: [93.0, 0.0, -52.0]
baseline_direction_hub: [0.0, 1.0, 0.0]
baseline_mm: 170.0
# Mounting of each camera: image x runs along image_right_sign * baseline_direction_hub (projected
# perpendicular to the optical axis), then the camera is rolled by image_roll_deg_* about its optical axis.
# The nominal pair is rolled by -/+32 deg so that the target columns, which the strong convergence tilts,
# appear upright in both images (an installer aligns the cameras that way). 180 deg more mounts a camera
# upside down, image_right_sign -1 mirrors it: used to test that nothing is hard-coded in the matcher.
image_roll_deg_left: -32.0
image_roll_deg_right: 32.0
image_right_sign: 1.0

# --- Target on the top face of the tension link, at zero blade angles. Disk (row r, column c) sits at
#   centre + (r - 1.5) * L1 * row_direction + (c - 0.5) * L1 * column_direction
# (r = 0: the E/F row; c = 0: the E column). The E/F row is the outboard one; the E column is on the -Y_f
# side. The target centre is 100 mm outboard of the bearing centre on the upper face of the tension link,
# 40 mm above the bearing axis (Z_f = -40).
target_centre_hub_mm: [100.0, 0.0, -40.0]
target_row_direction_hub: [-1.0, 0.0, 0.0]
target_column_direction_hub: [0.0, 1.0, 0.0]

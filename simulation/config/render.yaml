%YAML:1.0
# RSMS virtual rig: how the target images are rendered (simulation/image_renderer.{hpp,cpp}; the model and
# the measured numbers: simulation/docs/rendering.md). Read with cv::FileStorage; every key is required.
# Frames as in virtual_rig.yaml (hub frame F, mm). Each key: unit, [bounds], and what it does.

# --- Strobe: an array of four LEDs (paper §4.1: four Lumileds LXK8-PW40) on the top of the beanie, above
# the camera pair and 120-130 mm above the target, fired with the cameras. Irradiance at a surface point p from each LED at q:
#   E = cos^m(angle between the LED axis and p - q) * cos(incidence) / |p - q|^2
# The LED axes all point at led_aim_hub_mm. The positions were chosen by a scan for the most even light over
# the Table 3 extremes (docs/rendering.md); still, the parts of the plate farther from the LEDs or turned away
# from them are darker: the paper's main error source (§6.2.1).
# Positions, mm, each coordinate within +/-1000; a flat list of x y z triples (1..16 LEDs).
led_positions_hub_mm: [20.0, -50.0, -150.0,   20.0, 50.0, -150.0,   35.0, -50.0, -160.0,   35.0, 50.0, -160.0]
# mm, within +/-1000; where the LED axes point (outboard of the target centre, to even the light).
led_aim_hub_mm: [90.0, 0.0, -30.0]
# Beam profile exponent m, dimensionless [0, 50]: 1 is a Lambertian emitter, larger is narrower.
led_beam_exponent: 1.0
# DN [50, 255] of the brightest point of the white plate at zero blade angles (sets the camera gain).
white_peak_dn: 220.0

# --- Surfaces (diffuse reflectance, dimensionless [0, 1]).
reflectance_disk: 0.05        # the black disks
reflectance_plate: 0.85       # the white target plate
# DN [0, 255]: the hub and blade-root structure around the plate, at other depths and under light this
# model does not trace, rendered as a uniform mid-grey. Why a level and not a lit reflectance: a lit surface
# far from the LEDs falls below the blob threshold and would be a blob, which no installation would accept;
# 150 DN is clearly above the smart camera's threshold (110) and clearly below the plate's white (about 130 to
# 220 DN over the Table 3 poses), so the plate's outline is visible but never a blob.
background_dn: 150.0
# mm [0, 100]: white border of the plate beyond the outermost disk edges (all four sides).
plate_margin_mm: 6.0

# --- Sensor and lens (simulation/image_sensor.hpp).
psf_sigma_px: 0.5             # px [0, 5]: Gaussian point-spread function of the lens
read_noise_dn: 1.5            # DN [0, 50]: read noise, 1-sigma
dn_per_electron: 0.022        # DN/e- [0, 1]: conversion gain (shot noise)

# --- Exposure and vibration.
exposure_us: 10.0             # us [0, 10000]: the strobed exposure (paper §4.1)
time_samples: 4               # [1, 64]: instants within the exposure at which the blade pose is sampled
jitter_translation_mm: 0.05   # mm [0, 5]: 1-sigma per axis, random rigid offset of the camera pair per frame
jitter_rotation_deg: 0.01     # deg [0, 5]: 1-sigma per axis, rotation of the pair about its centre per frame

# --- Sunlight in the paper's three positions (§5.1.4); chosen per render with RenderOptions::sun.
# upper (45 deg above the hub plane, lighting the target at an angle): the sun reaches the target past the
# beanie's edge; a hub-fixed shadow line crosses the plate, and on its sunlit side the sun adds
# sun_upper_irradiance times the strobe's irradiance at the target centre: white saturates and the black
# disks there rise above the threshold (hidden) or are cut at the shadow line (a partial blob).
sun_upper_irradiance: 12.0                     # [0, 100], relative to the strobe at the target centre
sun_upper_shadow_point_hub_mm: [62.0, 0.0, -30.0]  # mm, within +/-1000: a point on the shadow line
sun_upper_lit_direction_hub: [0.8, 0.6, 0.0]   # unit: points from the shadow into the sunlit side
sun_upper_penumbra_mm: 1.0                     # mm [0.01, 50]: width of the shadow edge
# middle (in the hub plane, at the cameras' height): sunlight reaches one lens at a grazing angle and
# scatters in it (veiling glare): a bright gradient rising towards the image edge nearest the sun, strongest
# in the right camera. Glare DN = amplitude * exp(-distance / radius) from the source point (off the image).
sun_middle_glare_dn: 800.0                     # DN [0, 1000]: at the source point
sun_middle_source_px_right: [700.0, 250.0]     # px, within +/-5000: the source's image point, right camera
sun_middle_source_px_left: [700.0, 240.0]      # px, within +/-5000: the same, left camera
sun_middle_radius_px: 160.0                    # px [1, 5000]: e-folding distance of the glare
sun_middle_left_fraction: 0.35                 # [0, 1]: the left lens gets this share of the glare
# lower (pointing the beam straight into the lenses): the source is in the field of view beyond the target:
# a saturated core and a halo; a hub part between it and the lens (outside the strobe's beam, so unlit)
# stands out in silhouette against the halo as a dark region: an extra blob.
sun_lower_centre_px_left: [470.0, 60.0]        # px, within +/-5000: image point of the source, left camera
sun_lower_centre_px_right: [170.0, 60.0]       # px, within +/-5000: the same, right camera
sun_lower_core_radius_px: 22.0                 # px [0, 1000]: saturated core
sun_lower_halo_dn: 400.0                       # DN [0, 5000]: halo at the core's edge
sun_lower_halo_radius_px: 60.0                 # px [1, 5000]: e-folding distance of the halo
sun_lower_silhouette_offset_px: [-45.0, 20.0]  # px, within +/-1000: silhouette centre from the source centre
sun_lower_silhouette_axes_px: [12.0, 7.0]      # px, each [0.5, 500]: its semi-axes
sun_lower_silhouette_dn: 25.0                  # DN [0, 255]: its own (unlit) level

#!/bin/sh
# The static-target error budget: the traditional, ROI and pixel-offset methods swept over sensor
# noise, defocus blur, calibration rotation error and target distance (issue 19). Each sweep runs
# the three pipelines beside this file on the same points and writes one report (index.html:
# mean error against the swept value, one line per method, the paper's 3.62 mm on real cameras as
# a reference line). Figures: README.md beside this file.
#
#   sh pipelines/static-target/budget/sweeps.sh [OUT] [JOBS]     (from the repository's root)
#
# 4 of the scene's 10 ball positions per run; repeats vary each node's `seed` (the noise, the
# rotation's random axis). About 25 min of CPU in all on this 2-core machine.
set -eu
out=${1:-out/budget}
jobs=${2:-2}
vp=${VISIONPIPE:-build/bin/visionpipe}
here=pipelines/static-target/budget
methods="$here/traditional.yaml $here/roi.yaml $here/pixel-offset.yaml"
common="--frames 4 --threads 1 --jobs $jobs --plot evaluate.mean_error_mm --plot evaluate.max_error_mm
        --plot evaluate.missed_count --reference evaluate.mean_error_mm=3.62:paper-real-cameras"

# Read noise sigma (DN of 255) on both cameras; 3 noise draws per point.
$vp sweep $methods $common --repeat 3 --report "$out/noise" \
    --over imaging/noise_left.sigma_dn=0,1,2,4,8,16 --with imaging/noise_right.sigma_dn=0,1,2,4,8,16

# Defocus: a disk of this radius (px) on both cameras.
$vp sweep $methods $common --report "$out/blur" --set imaging/blur_left.kind=defocus \
    --set imaging/blur_right.kind=defocus \
    --over imaging/blur_left.size_px=0,1,2,4,8 --with imaging/blur_right.size_px=0,1,2,4,8

# Extrinsic rotation error of the calibration, about a random axis (2 axes per point).
$vp sweep $methods $common --repeat 2 --report "$out/rotation" \
    --over calibration_error.rotation_error_deg=0,0.005,0.01,0.02,0.05,0.1

# Target distance 0.5-3 m: the ball moved along the optical axis; what is tuned for 0.7 m follows
# it (Hough radii 0.75-1.3 x the ball's image radius 69.6 px / d, the coarse search's downscale,
# SGBM's disparity window 0.75 x 347.8 px / d + 256).
$vp sweep $methods $common --report "$out/distance" \
    --over distance_m=0.5,1,1.5,2,2.5,3 \
    --with scene.offset_m=[-0.2,0,0],[0.3,0,0],[0.8,0,0],[1.3,0,0],[1.8,0,0],[2.3,0,0] \
    --with locate.min_radius_px=104,52,35,26,21,17 --with locate.max_radius_px=181,90,60,45,36,30 \
    --with locate.downscale=4,4,4,3,2,2 \
    --with budget-traditional:match.min_disparity=512,256,160,128,96,80 \
    --with budget-roi:match.min_disparity=512,256,160,128,96,80 \
    --with budget-pixel-offset:locate_right.min_radius_px=104,52,35,26,21,17 \
    --with budget-pixel-offset:locate_right.max_radius_px=181,90,60,45,36,30 \
    --with budget-pixel-offset:locate_right.downscale=4,4,4,3,2,2 \
    --with budget-pixel-offset:circle_left.min_radius_px=104,52,35,26,21,17 \
    --with budget-pixel-offset:circle_left.max_radius_px=181,90,60,45,36,30 \
    --with budget-pixel-offset:circle_right.min_radius_px=104,52,35,26,21,17 \
    --with budget-pixel-offset:circle_right.max_radius_px=181,90,60,45,36,30

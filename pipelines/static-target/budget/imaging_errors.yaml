# What a real camera pair adds to the renderer's perfect images, for the static-target error
# budget: optical blur, an exposure/response difference of the right camera against the left
# (image.photometric: gain, gamma, offset, vignetting), then sensor noise (shot + read), each
# camera its own stream (image.noise mixes the camera name into its seed). Neutral by default:
# every stage passes its packet on. Swept by node, e.g.
#   --over imaging/noise_left.sigma_dn=0:8:2 --with imaging/noise_right.sigma_dn=0:8:2
#   --over imaging/exposure_right.gain=0.5,0.8,1,1.25,2
subgraph:
  inputs: [left, right]
  params: {sigma_dn: 0, full_well_e: 0, blur: defocus, blur_px: 0}
  outputs: {left: noise_left.image, right: noise_right.image}
nodes:
  - id: blur_left
    stage: image.blur
    params: {kind: $blur, size_px: $blur_px}
    inputs: {image: input.left}
  - id: blur_right
    stage: image.blur
    params: {kind: $blur, size_px: $blur_px}
    inputs: {image: input.right}
  - id: noise_left
    stage: image.noise
    params: {sigma_dn: $sigma_dn, full_well_e: $full_well_e}
    inputs: {image: blur_left.image}
  - id: exposure_right
    stage: image.photometric
    inputs: {image: blur_right.image}
  - id: noise_right
    stage: image.noise
    params: {sigma_dn: $sigma_dn, full_well_e: $full_well_e}
    inputs: {image: exposure_right.image}

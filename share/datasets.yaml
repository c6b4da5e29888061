# The public data sets visionpipe's pipelines and tests read, each under the data folder that the
# pipelines name ${data} (give it with --var data=DIR or VISIONPIPE_DATA; the default is
# ~/.local/share/visionpipe/data). `visionpipe data list` shows this catalogue and which sets a
# folder holds; `visionpipe data verify DIR [SET...]` checks each set found there: its layout (the
# files `layout.required` names, globs allowed) and, where the catalogue has a checksum list, every
# listed file's SHA-256.
#
# Each entry:
#   folder      where the set sits under the data folder
#   source      where it comes from (nothing is downloaded by visionpipe; fetch it from there)
#   cite        what to cite
#   layout      what the folder holds; `required`: files or globs that must be there
#   checksums   a sha256sum-format list (relative to this file; `sha256sum -c` reads it too) of the
#               files the project's copy holds, or null where no copy was at hand to list
#   used_by     the pipelines that read it (tests check every ${data}/... path of a pipeline
#               lies in a set of this catalogue)
#
# The checksum lists are of the copies the project's tests were written against (the shared data
# folder): for Middlebury 2001/2003 the scenes and masks listed in each scene's README.txt (the
# nonocc-lr.png masks are derived there, by a left-right check of the ground truth); for EuRoC a
# 4.7 s cut of V1_01_easy; for the RoboCup set 3 of its capture folders plus derived crops. A full
# download from the source holds more files: verify checks the listed ones and counts the others
# as extra (not an error). Made with:
#   (cd SET && find . -type f ! -name SHA256SUMS | sed 's|^\./||' | LC_ALL=C sort | xargs -d '\n' sha256sum)
datasets:
  - name: middlebury2001
    title: Middlebury stereo 2001 (tsukuba, venus, sawtooth, map)
    folder: middlebury2001
    source: https://vision.middlebury.edu/stereo/data/scenes2001/
    cite: D. Scharstein and R. Szeliski, "A taxonomy and evaluation of dense two-frame stereo correspondence algorithms", IJCV 47(1/2/3), 2002
    layout:
      description: >-
        one folder per scene; tsukuba scene1.row3.col3.ppm / scene1.row3.col4.ppm with
        truedisp.row3.col3.pgm (value/16); venus and sawtooth im2.ppm / im6.ppm with disp2.pgm
        (value/8); map im0.pgm / im1.pgm with disp0.pgm (value/8); masks nonocc.png, all.png,
        disc.png (255 = evaluated), nonocc-lr.png for sawtooth and map
      required:
        - tsukuba/scene1.row3.col3.ppm
        - tsukuba/scene1.row3.col4.ppm
        - tsukuba/truedisp.row3.col3.pgm
        - tsukuba/nonocc.png
        - venus/im2.ppm
        - venus/im6.ppm
        - venus/disp2.pgm
        - sawtooth/im2.ppm
        - sawtooth/im6.ppm
        - sawtooth/disp2.pgm
        - map/im0.pgm
        - map/im1.pgm
        - map/disp0.pgm
    checksums: datasets/middlebury2001.sha256
    used_by: [pipelines/measurement/base.yaml and the measurement pipelines that extend it]

  - name: middlebury2003
    title: Middlebury stereo 2003 (cones, teddy), quarter size
    folder: middlebury2003
    source: https://vision.middlebury.edu/stereo/data/scenes2003/
    cite: D. Scharstein and R. Szeliski, "High-accuracy stereo depth maps using structured light", CVPR 2003
    layout:
      description: >-
        cones/ and teddy/, each im2.ppm / im6.ppm (450x375) with disp2.pgm (value/4) and the masks
        nonocc.png, all.png, disc.png
      required: ["*/im2.ppm", "*/im6.ppm", "*/disp2.pgm", "*/nonocc.png"]
    checksums: datasets/middlebury2003.sha256
    used_by: [tests/plugins/stereo (--set over the measurement pipelines)]

  - name: middlebury2005
    title: Middlebury stereo 2005 (art, books, dolls, laundry, moebius, reindeer)
    folder: middlebury2005
    source: https://vision.middlebury.edu/stereo/data/scenes2005/
    cite: D. Scharstein and C. Pal, "Learning conditional random fields for stereo", CVPR 2007; H. Hirschmüller and D. Scharstein, "Evaluation of cost functions for stereo matching", CVPR 2007
    layout:
      description: >-
        one folder per scene (any of the three sizes), view1.png / view5.png with disp1.png and
        disp5.png (value/scale; 0 unknown), Illum*/Exp* sub-folders for the lighting and exposure
        variants
      required: ["*/view1.png", "*/view5.png", "*/disp1.png"]
    checksums: null
    used_by: [the later-generation figures of README "Stereo matchers" (kept outside the repository)]

  - name: middlebury2006
    title: Middlebury stereo 2006 (21 scenes)
    folder: middlebury2006
    source: https://vision.middlebury.edu/stereo/data/scenes2006/
    cite: D. Scharstein and C. Pal, "Learning conditional random fields for stereo", CVPR 2007
    layout:
      description: one folder per scene, view1.png / view5.png with disp1.png and disp5.png, Illum*/Exp* variants
      required: ["*/view1.png", "*/view5.png", "*/disp1.png"]
    checksums: null
    used_by: [the later-generation figures of README "Stereo matchers" (kept outside the repository)]

  - name: middlebury2014
    title: Middlebury stereo 2014 (MiddEval3 training, quarter size)
    folder: middlebury2014
    source: https://vision.middlebury.edu/stereo/data/scenes2014/ (MiddEval3-data-Q, MiddEval3-GT0-Q)
    cite: D. Scharstein et al., "High-resolution stereo datasets with subpixel-accurate ground truth", GCPR 2014
    layout:
      description: >-
        one folder per scene, im0.png / im1.png, disp0GT.pfm (inf unknown), mask0nocc.png
        (255 = non-occluded), calib.txt (cam0, cam1, doffs, baseline, ndisp)
      required: ["*/im0.png", "*/im1.png", "*/disp0GT.pfm", "*/calib.txt"]
    checksums: null
    used_by: [the later-generation figures of README "Stereo matchers" (kept outside the repository)]

  - name: euroc-v1_01-micro
    title: EuRoC MAV V1_01_easy, first 4.7 s (stereo + IMU + ground truth)
    folder: euroc-v1_01-micro
    source: https://projects.asl.ethz.ch/datasets/doku.php?id=kmavvisualinertialdatasets (V1_01_easy, ASL format), cut to its first 4.7 s; ground truth of OpenVINS
    cite: M. Burri et al., "The EuRoC micro aerial vehicle datasets", IJRR 35(10), 2016
    layout:
      description: >-
        ASL layout: mav0/cam0 and mav0/cam1 (data.csv, data/<timestamp>.png, sensor.yaml with
        intrinsics, radtan distortion and T_BS), mav0/imu0 (data.csv, 200 Hz, sensor.yaml),
        mav0/state_groundtruth_estimate0, gt_openvins/V1_01_easy.csv (ASL poses at camera rate)
      required:
        - mav0/cam0/data.csv
        - mav0/cam0/sensor.yaml
        - mav0/cam0/data/*.png
        - mav0/cam1/data.csv
        - mav0/cam1/sensor.yaml
        - mav0/imu0/data.csv
        - gt_openvins/V1_01_easy.csv
    checksums: datasets/euroc-v1_01-micro.sha256
    used_by: [pipelines/euroc/stereo-imu.yaml]

  - name: tum-rgbd
    title: TUM RGB-D (any sequence, e.g. freiburg1_xyz)
    folder: tum-rgbd
    source: https://cvg.cit.tum.de/data/datasets/rgbd-dataset/download (the .tgz of a sequence, unpacked)
    cite: J. Sturm et al., "A benchmark for the evaluation of RGB-D SLAM systems", IROS 2012
    layout:
      description: >-
        one folder per sequence: rgb.txt and depth.txt (timestamp file), rgb/*.png, depth/*.png
        (16 bit, 5000 per metre), groundtruth.txt (timestamp tx ty tz qx qy qz qw),
        accelerometer.txt; io.tum_rgbd reads this layout
      required: ["*/rgb.txt", "*/depth.txt", "*/groundtruth.txt"]
    checksums: null
    used_by: [io.tum_rgbd (tests render the layout themselves; no copy is at hand here)]

  - name: robocup_msl_ball
    title: RoboCup Middle-Size-League ball frames (YOLO labels) and 32x32 crops
    folder: detect/robocup_msl_ball
    source: https://github.com/andrepool/robocup_ml (HEAD 45430e3b, 3 of its capture folders); crops derived by make_crops.py (seed 12345)
    cite: A. Pool, robocup_ml (Apache-2.0)
    layout:
      description: >-
        images/<date>/<robot>/*.jpg (608x800) with a YOLO .txt label beside each (class cx cy w h,
        normalised; class 0 ball), obj.names; pos/ and neg/ 32x32 crops with pos.csv / neg.csv
        naming each crop's source frame
      required: [obj.names, pos.csv, neg.csv, "pos/*.png", "neg/*.png", "images/*/*/*.jpg"]
    checksums: datasets/robocup_msl_ball.sha256
    used_by:
      - pipelines/detect/ball-hsv.yaml
      - pipelines/cooperative/ball-train-hog.yaml
      - pipelines/cooperative/ball-detector-hog.yaml
      - pipelines/cooperative/ball-frames-train-hog.yaml
      - pipelines/cooperative/ball-frames-detector-hog.yaml

  - name: colornames
    title: Color Names table w2c (van de Weijer et al.)
    folder: colornames
    source: the published w2c table, via github.com/ToyOwl/Lenta-Hack-OCR w2c.npy (see its README.txt)
    cite: J. van de Weijer, C. Schmid, J. Verbeek and D. Larlus, "Learning color names for real-world applications", IEEE TIP 18(7), 2009
    layout:
      description: w2c.csv, 32768 rows x 11 probabilities (black ... yellow), row = R/8 + 32 G/8 + 1024 B/8
      required: [w2c.csv]
    checksums: datasets/colornames.sha256
    used_by: [tests/plugins/hogcn (the shipped table share/colornames/ is checked against it)]

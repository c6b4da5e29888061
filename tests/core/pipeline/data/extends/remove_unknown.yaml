extends: ../stereo/base.yaml
remove: [view, veiw]

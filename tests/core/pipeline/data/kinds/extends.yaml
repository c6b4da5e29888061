# The base is missing.
extends: missing.yaml

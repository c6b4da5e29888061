name: variables-derived
description: extends base.yaml and gives `start` another default (test fixture)
extends: base.yaml
vars:
  start: 7

name: variables-base
description: a base that declares a default its derived file replaces (test fixture)
vars:
  start: 5
  count: 2
nodes:
  - {id: x, stage: test.counter, params: {count: "${count}", start: "${start}"}}
  - {id: record, stage: test.record, inputs: {in: x.value}}

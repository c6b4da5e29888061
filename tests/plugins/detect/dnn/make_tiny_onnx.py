#!/usr/bin/env python3
"""Writes a tiny YOLOv5-style ONNX network whose output is known analytically (detect_dnn_test).

Input  "images" [1, 3, 64, 64] (RGB, 0..1). A 1x1 convolution with stride 16 samples the top-left
pixel of each of the 4x4 cells of 16x16 px; a constant is added to put the box of each cell in
input pixels; the result [1, 7, 4, 4] is reshaped and transposed into rows [1, 16, 7]:
    cx = 16*col + 8, cy = 16*row + 8, w = 20, h = 12           (input pixels)
    objectness = 0.9 * R, class 0 = 0.8 * G, class 1 = 0.7 * B  (probabilities, linear in the input)
Row index = 4*row + col. With --layout 4d the reshape/transpose is left out, so the output is the
[1, 7, 4, 4] map, which no YOLO decoding accepts (the test checks the error).

usage: make_tiny_onnx.py OUT.onnx [--layout rows|4d]
"""
import argparse

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

CELL = 16
GRID = 4
CHANNELS = 7  # cx, cy, w, h, objectness, class 0, class 1


def build(layout):
    weights = np.zeros((CHANNELS, 3, 1, 1), dtype=np.float32)
    weights[4, 0, 0, 0] = 0.9  # objectness from R
    weights[5, 1, 0, 0] = 0.8  # class 0 from G
    weights[6, 2, 0, 0] = 0.7  # class 1 from B
    bias = np.zeros((CHANNELS,), dtype=np.float32)
    grid = np.zeros((1, CHANNELS, GRID, GRID), dtype=np.float32)
    for row in range(GRID):
        for col in range(GRID):
            grid[0, 0, row, col] = CELL * col + CELL / 2
            grid[0, 1, row, col] = CELL * row + CELL / 2
            grid[0, 2, row, col] = 20.0
            grid[0, 3, row, col] = 12.0
    initializers = [
        numpy_helper.from_array(weights, "conv_w"),
        numpy_helper.from_array(bias, "conv_b"),
        numpy_helper.from_array(grid, "grid"),
    ]
    nodes = [
        helper.make_node("Conv", ["images", "conv_w", "conv_b"], ["conv"], kernel_shape=[1, 1],
                         strides=[CELL, CELL]),
        helper.make_node("Add", ["conv", "grid"], ["boxes_map"]),
    ]
    if layout == "rows":
        initializers.append(numpy_helper.from_array(np.array([1, CHANNELS, GRID * GRID], dtype=np.int64), "shape"))
        nodes += [
            helper.make_node("Reshape", ["boxes_map", "shape"], ["flat"]),
            helper.make_node("Transpose", ["flat"], ["output"], perm=[0, 2, 1]),
        ]
        out_shape = [1, GRID * GRID, CHANNELS]
    else:
        nodes.append(helper.make_node("Identity", ["boxes_map"], ["output"]))
        out_shape = [1, CHANNELS, GRID, GRID]
    graph = helper.make_graph(
        nodes, "tiny_yolo_rows",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, GRID * CELL, GRID * CELL])],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT, out_shape)],
        initializers)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 12)], producer_name="visionpipe-test")
    model.ir_version = 7
    onnx.checker.check_model(model)
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output")
    parser.add_argument("--layout", choices=["rows", "4d"], default="rows")
    args = parser.parse_args()
    onnx.save(build(args.layout), args.output)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Trains visionpipe's small single-class YOLO-style detector and exports it to ONNX for detect.dnn.

Input: labelled frame sets written by io.labelled_image_writer (layout frames: an image per frame,
its darknet/YOLO label file beside it, list.txt naming the frames), e.g. by
pipelines/panoramic/detector-training-data.yaml (training) and detector-test-data.yaml (held
back). Images must be binary PPM (filename: "{index:06}.ppm"): Debian's python3-torch has no image
decoder beside it (no OpenCV, no Pillow), and a PPM is read with numpy alone.

The network (108 302 weights, 440 kB of ONNX): seven 3x3 convolutions of 8, 16, 32, 32, 64, 64, 64
channels with batch norm and leaky ReLU (strides 2, 2, 2, 1, 2, 1, 1: one cell every 16 input
pixels, 28 x 13 cells at the default 448 x 208 input), then three 1x1 heads per cell:
box centre (2), box size (2), objectness and class (2). One anchor (a square of `--anchor` px):
the targets are spheres and balls, whose boxes are square. The ONNX graph decodes itself, as
detect.dnn's `yolo_raw` decoding wants: output [1, N, 6] = cx, cy, w, h in network-input pixels,
objectness and class probability, with cx = (cell_x + sigmoid(tx)) * 16, w = anchor * exp(tw) and
sigmoids on the two probabilities. Only ops OpenCV 4.6's ONNX importer loads are used (Conv,
LeakyRelu, Sigmoid, Exp, Mul/Add by a scalar, Add of a constant of the same shape, Concat,
Reshape, Transpose); the script checks the exported op list.

Input to the network: the image letterboxed like detect.dnn's `resize: letterbox` (scaled to fit
with its aspect ratio, bilinear like cv::resize INTER_LINEAR, centred, padded with grey 127),
RGB (swap_rb true), scaled by 1/255.

Training: every cell whose centre a truth box's centre falls in is a positive (objectness 1,
class 1, box regressed: centre offset by binary cross-entropy, log size by squared error);
every other cell is a negative for the objectness (binary cross-entropy summed over cells).
Adam with a one-cycle schedule, 12 epochs of batches of 16; half of the frames without a robot
are kept (--empty-fraction, a seeded draw: most frames are empty). Fixed seeds (torch, numpy,
Python) and thread count: a rerun gives the same model up to floating-point summation order.
Augmentation: horizontal flip, gain and offset jitter. About 15 min on this loaded 2-core machine
(about 40 s an epoch when it is not shared).

Real frames (--train-crop): the RoboCup ball frames (pipelines/detect/ball-net-data.yaml writes
their training and held-back parts, split as the HOG + CN ball pipelines split them, as PPM sets)
are 608 x 800 and their balls small, so the input is the whole frame at factor 1, and training
runs on one random 256 px crop per frame and epoch (the network is fully convolutional: the
exported graph takes the whole input), half of them placed around a ball, cut at up to 1.25x
either way and resized (--scale-jitter) for sizes the 334 training balls do not cover; every frame
is kept (--empty-fraction 1: the 14 without a ball are hard negatives). The exact command is in
share/models/robocup-ball-net.json ("command").

Held-back AP: the exported decoding run on the held-back sets (PyTorch, the same maths as the
ONNX graph), boxes scoring >= 0.01 kept, NMS at IoU 0.4, then VOC all-point AP at IoU 0.5 over
all frames (eval.detection's definition). The authoritative figures are eval.detection's, from
running the shipped model in a pipeline (pipelines/panoramic/detector-net.yaml).

Writes to --output: <name>.onnx, <name>.names (the class name) and <name>.json (the record: data
folders, frame and box counts, seeds, epochs, loss per epoch, held-back AP per set, time).

  /usr/bin/python3 share/training/train_detector.py --train out/net-data/train --test out/net-data/test \
      --output out/net-model --name panoramic-robot-net --class-name robot
  (the real ball frames: pipelines/detect/ball-net-data.yaml's header)
"""

import argparse
import json
import math
import os
import random
import shlex
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

STRIDE = 16
PAD_VALUE = 127


def read_ppm(path):
    """An 8-bit binary PPM (P6) as an H x W x 3 RGB array."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while data[pos:pos + 1] not in (b"\n", b""):
                pos += 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    pos += 1  # the single whitespace after maxval
    if fields[0] != b"P6" or int(fields[3]) != 255:
        sys.exit(f"{path}: not an 8-bit binary PPM (P6, maxval 255); write the set with filename '{{index:06}}.ppm'")
    width, height = int(fields[1]), int(fields[2])
    if len(data) - pos < width * height * 3:
        sys.exit(f"{path}: truncated ({len(data) - pos} bytes of pixels, {width}x{height}x3 needed)")
    return np.frombuffer(data, np.uint8, width * height * 3, pos).reshape(height, width, 3)


def read_labels(path, width, height, class_id):
    """The boxes of a YOLO label file in the SDK's pixel convention (x0, y0, x1, y1; pixel centres
    at integers), only those of class_id (None: every class)."""
    boxes = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) != 5:
                sys.exit(f"{path}:{number}: expected 'class cx cy w h', got '{line.strip()}'")
            label = int(fields[0])
            cx, cy, w, h = (float(v) for v in fields[1:])
            if class_id is not None and label != class_id:
                continue
            boxes.append((cx * width - w * width / 2, cy * height - h * height / 2,
                          cx * width + w * width / 2, cy * height + h * height / 2))
    return boxes


def find_lists(root):
    lists = []
    for folder, _, files in sorted(os.walk(root)):
        if "list.txt" in files:
            lists.append(os.path.join(folder, "list.txt"))
    if not lists:
        sys.exit(f"{root}: no list.txt below it (write the set with io.labelled_image_writer, layout frames)")
    return lists


class Letterbox:
    """detect.dnn's letterbox: one factor, the fitted image centred, the rest grey."""

    def __init__(self, width, height, input_width, input_height):
        factor = min(input_width / width, input_height / height)
        self.fitted_w = min(max(int(math.floor(width * factor + 0.5)), 1), input_width)
        self.fitted_h = min(max(int(math.floor(height * factor + 0.5)), 1), input_height)
        self.left = (input_width - self.fitted_w) // 2
        self.top = (input_height - self.fitted_h) // 2
        self.factor_x = self.fitted_w / width
        self.factor_y = self.fitted_h / height
        self.input_width, self.input_height = input_width, input_height

    def image(self, rgb):
        x = torch.from_numpy(rgb.copy()).permute(2, 0, 1)[None].float()
        x = F.interpolate(x, size=(self.fitted_h, self.fitted_w), mode="bilinear", align_corners=False)
        out = torch.full((3, self.input_height, self.input_width), float(PAD_VALUE))
        out[:, self.top:self.top + self.fitted_h, self.left:self.left + self.fitted_w] = x[0]
        return out.round().clamp(0, 255).to(torch.uint8)

    def box(self, b):
        # SDK pixels (centre of pixel 0 at 0) -> network-input pixels (corner at 0): detect.dnn's
        # mapping image = (net - offset) / factor - 0.5, inverted.
        x0, y0, x1, y1 = b
        return ((x0 + 0.5) * self.factor_x + self.left, (y0 + 0.5) * self.factor_y + self.top,
                (x1 + 0.5) * self.factor_x + self.left, (y1 + 0.5) * self.factor_y + self.top)


def load_set(root, input_width, input_height, class_id):
    images, boxes, frames_with_box = [], [], 0
    for list_file in find_lists(root):
        folder = os.path.dirname(list_file)
        with open(list_file) as f:
            names = [line.strip() for line in f if line.strip() and not line.startswith("#")]
        for name in names:
            rgb = read_ppm(os.path.join(folder, name))
            letterbox = Letterbox(rgb.shape[1], rgb.shape[0], input_width, input_height)
            truth = read_labels(os.path.join(folder, os.path.splitext(name)[0] + ".txt"), rgb.shape[1], rgb.shape[0],
                                class_id)
            images.append(letterbox.image(rgb))
            boxes.append(torch.tensor([letterbox.box(b) for b in truth], dtype=torch.float32).reshape(-1, 4))
            frames_with_box += bool(truth)
    return torch.stack(images), boxes, {"folder": root, "lists": len(find_lists(root)), "frames": len(images),
                                        "frames_with_box": frames_with_box,
                                        "boxes": int(sum(len(b) for b in boxes))}


def conv(cin, cout, stride):
    return [nn.Conv2d(cin, cout, 3, stride, 1, bias=False), nn.BatchNorm2d(cout), nn.LeakyReLU(0.1)]


class Detector(nn.Module):
    def __init__(self):
        super().__init__()
        self.body = nn.Sequential(*conv(3, 8, 2), *conv(8, 16, 2), *conv(16, 32, 2), *conv(32, 32, 1),
                                  *conv(32, 64, 2), *conv(64, 64, 1), *conv(64, 64, 1))
        self.centre = nn.Conv2d(64, 2, 1)
        self.size = nn.Conv2d(64, 2, 1)
        self.confidence = nn.Conv2d(64, 2, 1)  # objectness, class
        nn.init.constant_(self.confidence.bias, -4.0)  # start near "nothing here": most cells are empty

    def forward(self, x):
        features = self.body(x)
        return self.centre(features), self.size(features), self.confidence(features)


class Decoded(nn.Module):
    """The network with its decoding, as exported: [1, N, 6] rows of cx, cy, w, h (input pixels),
    objectness, class probability."""

    def __init__(self, detector, grid_w, grid_h, anchor):
        super().__init__()
        self.detector, self.anchor, self.cells = detector, float(anchor), grid_w * grid_h
        ys, xs = torch.meshgrid(torch.arange(grid_h, dtype=torch.float32), torch.arange(grid_w, dtype=torch.float32),
                                indexing="ij")
        self.register_buffer("grid", torch.stack([xs, ys])[None] * STRIDE)  # [1, 2, H, W], cell corners

    def forward(self, x):
        centre, size, confidence = self.detector(x)  # x already scaled to 0..1 (detect.dnn scale 1/255)
        xy = torch.sigmoid(centre) * STRIDE + self.grid
        wh = torch.exp(size) * self.anchor
        rows = torch.cat([xy, wh, torch.sigmoid(confidence)], 1)
        return rows.reshape(-1, 6, self.cells).permute(0, 2, 1)  # a constant shape: no Shape ops in the graph


def loss_of(detector, images, boxes, anchor):
    centre, size, confidence = detector(images)
    n, _, grid_h, grid_w = centre.shape
    objectness = torch.zeros(n, grid_h, grid_w)
    box_loss = torch.zeros(())
    class_loss = torch.zeros(())
    positives = 0
    for i, b in enumerate(boxes):
        if len(b) == 0:
            continue
        cx, cy = (b[:, 0] + b[:, 2]) / 2, (b[:, 1] + b[:, 3]) / 2
        w, h = (b[:, 2] - b[:, 0]).clamp(min=1.0), (b[:, 3] - b[:, 1]).clamp(min=1.0)
        gx = (cx / STRIDE).floor().clamp(0, grid_w - 1).long()
        gy = (cy / STRIDE).floor().clamp(0, grid_h - 1).long()
        objectness[i, gy, gx] = 1.0
        offset = torch.stack([cx / STRIDE - gx, cy / STRIDE - gy], 1).clamp(0, 1)
        # centre[i] first: centre[i, :, gy, gx] would put the indexed dimension in front.
        box_loss = box_loss + F.binary_cross_entropy_with_logits(centre[i][:, gy, gx].t(), offset, reduction="sum")
        log_size = torch.stack([torch.log(w / anchor), torch.log(h / anchor)], 1)
        box_loss = box_loss + ((size[i][:, gy, gx].t() - log_size) ** 2).sum()
        class_loss = class_loss + F.binary_cross_entropy_with_logits(confidence[i, 1, gy, gx],
                                                                     torch.ones(len(b)), reduction="sum")
        positives += len(b)
    object_loss = F.binary_cross_entropy_with_logits(confidence[:, 0], objectness, reduction="sum")
    return (object_loss + 5.0 * box_loss + class_loss) / n


def augment(images, boxes, generator, input_width):
    images = images.float()
    out_boxes = []
    flip = torch.rand(len(images), generator=generator) < 0.5
    gain = 0.8 + 0.4 * torch.rand(len(images), 1, 1, 1, generator=generator)
    bias = -20 + 40 * torch.rand(len(images), 1, 1, 1, generator=generator)
    images = (images * gain + bias).clamp(0, 255)
    for i, b in enumerate(boxes):
        if flip[i]:
            images[i] = images[i].flip(-1)
            b = torch.stack([input_width - b[:, 2], b[:, 1], input_width - b[:, 0], b[:, 3]], 1) if len(b) else b
        out_boxes.append(b)
    return images, out_boxes


def random_crops(images, boxes, generator, side, positive_fraction, scale_jitter):
    """One square crop of `side` network-input pixels per image, for training a fully convolutional
    network on parts of large frames (--train-crop): a share of positive_fraction is placed so that
    a randomly chosen truth box's centre falls inside it (small objects are rare in a frame; a
    uniformly placed crop would hold one only now and then), the rest uniformly. With scale_jitter s
    the crop is cut at side * f (f log-uniform in [1 / (1 + s), 1 + s]) and resized to side
    (bilinear), so the network sees every object at sizes a factor (1 + s) either way. Boxes keep
    their full extent (the network sees the whole object in a frame); only those whose centre falls
    inside the crop are kept."""
    n, _, height, width = images.shape
    out_images = torch.empty(n, 3, side, side)
    out_boxes = []
    uniform = torch.rand(n, 4, generator=generator)
    for i in range(n):
        b = boxes[i]
        factor = math.exp((2 * float(uniform[i, 0]) - 1) * math.log1p(scale_jitter)) if scale_jitter > 0 else 1.0
        cut = min(max(int(round(side * factor)), STRIDE), width, height)
        if len(b) and float(uniform[i, 1]) < positive_fraction:
            k = int(torch.randint(len(b), (1,), generator=generator))
            cx, cy = float(b[k, 0] + b[k, 2]) / 2, float(b[k, 1] + b[k, 3]) / 2
            x0 = cx - cut * (0.1 + 0.8 * float(uniform[i, 2]))  # the centre at 10-90 % of the crop
            y0 = cy - cut * (0.1 + 0.8 * float(uniform[i, 3]))
        else:
            x0, y0 = (width - cut) * float(uniform[i, 2]), (height - cut) * float(uniform[i, 3])
        x0 = int(min(max(round(x0), 0), width - cut))
        y0 = int(min(max(round(y0), 0), height - cut))
        crop = images[i:i + 1, :, y0:y0 + cut, x0:x0 + cut].float()
        if cut != side:
            crop = F.interpolate(crop, size=(side, side), mode="bilinear", align_corners=False)
        out_images[i] = crop[0]
        if len(b):
            shifted = (b - torch.tensor([x0, y0, x0, y0], dtype=torch.float32)) * (side / cut)
            centre_x, centre_y = (shifted[:, 0] + shifted[:, 2]) / 2, (shifted[:, 1] + shifted[:, 3]) / 2
            b = shifted[(centre_x >= 0) & (centre_x < side) & (centre_y >= 0) & (centre_y < side)]
        out_boxes.append(b)
    return out_images, out_boxes


def nms(boxes, scores, threshold):
    order = np.argsort(-scores, kind="stable")
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        rest = order[1:]
        ix0 = np.maximum(boxes[i, 0], boxes[rest, 0])
        iy0 = np.maximum(boxes[i, 1], boxes[rest, 1])
        ix1 = np.minimum(boxes[i, 2], boxes[rest, 2])
        iy1 = np.minimum(boxes[i, 3], boxes[rest, 3])
        inter = np.clip(ix1 - ix0, 0, None) * np.clip(iy1 - iy0, 0, None)
        area = lambda b: (b[..., 2] - b[..., 0]) * (b[..., 3] - b[..., 1])
        iou = inter / (area(boxes[i]) + area(boxes[rest]) - inter)
        order = rest[iou <= threshold]
    return keep


def iou_matrix(a, b):
    ix0 = np.maximum(a[:, None, 0], b[None, :, 0])
    iy0 = np.maximum(a[:, None, 1], b[None, :, 1])
    ix1 = np.minimum(a[:, None, 2], b[None, :, 2])
    iy1 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(ix1 - ix0, 0, None) * np.clip(iy1 - iy0, 0, None)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    return inter / (area_a[:, None] + area_b[None, :] - inter)


def average_precision(decoded, images, boxes, score_threshold=0.01, nms_threshold=0.4, iou=0.5):
    """VOC all-point AP at `iou` over the set, detections matched greedily by score per frame."""
    ranked, relevant = [], sum(len(b) for b in boxes)
    with torch.no_grad():
        for start in range(0, len(images), 32):
            rows = decoded(images[start:start + 32].float() / 255.0).numpy()
            for k, r in enumerate(rows):
                score = r[:, 4] * r[:, 5]
                r = r[score >= score_threshold]
                score = score[score >= score_threshold]
                xyxy = np.stack([r[:, 0] - r[:, 2] / 2, r[:, 1] - r[:, 3] / 2,
                                 r[:, 0] + r[:, 2] / 2, r[:, 1] + r[:, 3] / 2], 1)
                keep = nms(xyxy, score, nms_threshold)
                xyxy, score = xyxy[keep], score[keep]
                truth = boxes[start + k].numpy()
                matched = np.zeros(len(truth), bool)
                overlaps = iou_matrix(xyxy, truth) if len(truth) and len(xyxy) else None
                for d in range(len(xyxy)):
                    hit = False
                    if overlaps is not None:
                        candidates = np.where(~matched, overlaps[d], -1.0)
                        best = int(np.argmax(candidates))
                        if candidates[best] >= iou:
                            matched[best] = hit = True
                    ranked.append((float(score[d]), hit))
    if relevant == 0:
        return float("nan")
    ranked.sort(key=lambda t: -t[0])  # stable: frame order among equal scores
    hits = np.cumsum([h for _, h in ranked]) if ranked else np.zeros(0)
    precision = hits / np.arange(1, len(ranked) + 1) if ranked else np.zeros(0)
    recall = hits / relevant if ranked else np.zeros(0)
    precision = np.concatenate([[0.0], precision, [0.0]])
    recall = np.concatenate([[0.0], recall, [recall[-1] if len(recall) else 0.0]])
    for i in range(len(precision) - 2, -1, -1):
        precision[i] = max(precision[i], precision[i + 1])
    return float(np.sum((recall[1:] - recall[:-1]) * precision[1:]))


def inline_constant_identities(path):
    """PyTorch's exporter shares equal weight tensors through Identity nodes on initializers; OpenCV's
    importer wants layer inputs there, so each such Identity becomes an initializer of its own."""
    import onnx  # python3-onnx (.ci/setup)
    model = onnx.load(path)
    initializers = {i.name: i for i in model.graph.initializer}
    for node in list(model.graph.node):
        if node.op_type == "Identity" and node.input[0] in initializers:
            copy = onnx.TensorProto()
            copy.CopyFrom(initializers[node.input[0]])
            copy.name = node.output[0]
            model.graph.initializer.append(copy)
            model.graph.node.remove(node)
    onnx.save(model, path)


def check_onnx_ops(path):
    import onnx
    model = onnx.load(path)
    onnx.checker.check_model(model)
    supported = {"Conv", "LeakyRelu", "Sigmoid", "Exp", "Mul", "Add", "Concat", "Reshape", "Transpose", "Constant",
                 "Div"}
    ops = sorted({node.op_type for node in model.graph.node})
    unexpected = [op for op in ops if op not in supported]
    if unexpected:
        sys.exit(f"{path}: ops {unexpected} are outside the set checked with OpenCV 4.6's ONNX importer")
    return ops


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--train", required=True, help="folder of training sets (every list.txt below it)")
    parser.add_argument("--test", required=True, action="append",
                        help="folder of a held-back set (repeat for several: AP per set)")
    parser.add_argument("--output", required=True, help="folder for <name>.onnx, .names, .json")
    parser.add_argument("--name", default="panoramic-robot-net")
    parser.add_argument("--class-name", default="robot")
    parser.add_argument("--class-id", type=int, default=None, help="train on this label only (default: every box)")
    parser.add_argument("--input-width", type=int, default=448)
    parser.add_argument("--input-height", type=int, default=208)
    parser.add_argument("--anchor", type=float, default=24.0, help="anchor side, network-input pixels")
    parser.add_argument("--epochs", type=int, default=12)
    parser.add_argument("--batch", type=int, default=16)
    parser.add_argument("--empty-fraction", type=float, default=0.5,
                        help="share of the training frames without a box kept (a seeded draw): most frames are empty")
    parser.add_argument("--learning-rate", type=float, default=2e-3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--train-crop", type=int, default=0,
                        help="train on one random square crop of this side (network-input px, a multiple of 16) per "
                             "frame and epoch instead of the whole input: large frames (0: whole input)")
    parser.add_argument("--crop-positive-fraction", type=float, default=0.5,
                        help="with --train-crop: share of crops placed around a truth box")
    parser.add_argument("--scale-jitter", type=float, default=0.0,
                        help="with --train-crop: crops cut at a size up to a factor (1 + this) either way, resized")
    parser.add_argument("--data-note", default="", help="how the sets were rendered (pipelines, seeds): into the record")
    args = parser.parse_args()
    if args.input_width % STRIDE or args.input_height % STRIDE:
        sys.exit(f"--input-width and --input-height must be multiples of {STRIDE}")
    if args.train_crop and (args.train_crop % STRIDE or args.train_crop > min(args.input_width, args.input_height)):
        sys.exit(f"--train-crop must be a multiple of {STRIDE} no larger than the input")
    if args.scale_jitter and not args.train_crop:
        sys.exit("--scale-jitter needs --train-crop")

    started = time.time()
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)

    train_images, train_boxes, train_info = load_set(args.train, args.input_width, args.input_height, args.class_id)
    tests = [(folder,) + load_set(folder, args.input_width, args.input_height, args.class_id) for folder in args.test]
    empty = [i for i, b in enumerate(train_boxes) if len(b) == 0]
    dropped = set(random.Random(args.seed).sample(empty, len(empty) - round(args.empty_fraction * len(empty))))
    kept = [i for i in range(len(train_boxes)) if i not in dropped]
    train_images, train_boxes = train_images[kept], [train_boxes[i] for i in kept]
    train_info["frames_trained_on"] = len(kept)
    train_info["empty_fraction_kept"] = args.empty_fraction
    print(f"train: {train_info}", flush=True)
    for folder, _, _, info in tests:
        print(f"held back: {info}", flush=True)

    detector = Detector()
    grid_w, grid_h = args.input_width // STRIDE, args.input_height // STRIDE
    optimiser = torch.optim.Adam(detector.parameters(), lr=args.learning_rate)
    steps_per_epoch = math.ceil(len(train_images) / args.batch)
    schedule = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=args.learning_rate, epochs=args.epochs,
                                                   steps_per_epoch=steps_per_epoch)
    generator = torch.Generator().manual_seed(args.seed)
    epoch_losses = []
    for epoch in range(args.epochs):
        detector.train()
        order = torch.randperm(len(train_images), generator=generator)
        total = 0.0
        for start in range(0, len(order), args.batch):
            batch = order[start:start + args.batch]
            images, boxes = train_images[batch], [train_boxes[i] for i in batch]
            if args.train_crop:
                images, boxes = random_crops(images, boxes, generator, args.train_crop, args.crop_positive_fraction,
                                             args.scale_jitter)
            images, boxes = augment(images, boxes, generator, images.shape[-1])
            loss = loss_of(detector, images / 255.0, boxes, args.anchor)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            schedule.step()
            total += float(loss) * len(batch)
        epoch_losses.append(total / len(order))
        print(f"epoch {epoch + 1}/{args.epochs}: loss {epoch_losses[-1]:.4f} ({time.time() - started:.0f} s)",
              flush=True)

    detector.eval()
    decoded = Decoded(detector, grid_w, grid_h, args.anchor).eval()
    held_back = {}
    for folder, images, boxes, info in tests:
        held_back[folder] = dict(info, average_precision_pct=100.0 * average_precision(decoded, images, boxes))
        print(f"held back {folder}: AP@0.5 {held_back[folder]['average_precision_pct']:.2f} %", flush=True)

    os.makedirs(args.output, exist_ok=True)
    onnx_path = os.path.join(args.output, args.name + ".onnx")
    dummy = torch.zeros(1, 3, args.input_height, args.input_width)
    torch.onnx.export(decoded, dummy, onnx_path, opset_version=11, input_names=["images"],
                      output_names=["detections"], do_constant_folding=True)
    inline_constant_identities(onnx_path)
    ops = check_onnx_ops(onnx_path)
    with open(os.path.join(args.output, args.name + ".names"), "w") as f:
        f.write(args.class_name + "\n")
    record = {
        "model": args.name + ".onnx",
        "script": "share/training/train_detector.py",
        "command": shlex.join(["/usr/bin/python3", "share/training/train_detector.py"] + sys.argv[1:]),
        "data_note": args.data_note,
        "train": train_info,
        "held_back": list(held_back.values()),
        "input": {"width": args.input_width, "height": args.input_height, "resize": "letterbox",
                  "pad_value": PAD_VALUE, "channels": "RGB (swap_rb true)", "scale": "1/255"},
        "network": {"weights": int(sum(p.numel() for p in detector.parameters())), "stride": STRIDE,
                    "anchor_px": args.anchor, "onnx_opset": 11, "onnx_ops": ops,
                    "onnx_bytes": os.path.getsize(onnx_path)},
        "training": {"epochs": args.epochs, "batch": args.batch, "empty_fraction": args.empty_fraction, "learning_rate": args.learning_rate,
                     "schedule": "one-cycle", "seed": args.seed, "threads": args.threads,
                     "train_crop_px": args.train_crop or None,
                     "crop_positive_fraction": args.crop_positive_fraction if args.train_crop else None,
                     "scale_jitter": args.scale_jitter if args.train_crop else None,
                     "loss_per_epoch": [round(v, 5) for v in epoch_losses], "final_loss": round(epoch_losses[-1], 5),
                     "seconds": round(time.time() - started, 1),
                     "torch": torch.__version__},
    }
    with open(os.path.join(args.output, args.name + ".json"), "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
    print(f"wrote {onnx_path} ({record['network']['onnx_bytes']} bytes), ops {ops}", flush=True)


if __name__ == "__main__":
    main()

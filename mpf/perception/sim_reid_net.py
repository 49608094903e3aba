"""The sim_reid descriptor network (torch): a small depthwise-separable re-ID net.

Input (K, 3, 128, 64) crops standardised with ImageNet mean/std (RGB); output (K, dim)
embeddings (BN-neck: batch-normalised, not yet L2-normalised). The trunk halves the
resolution four times to an (8, 4) map; the head pools it globally and in
``PARTS`` horizontal stripes (top to bottom: head and shoulders ... feet), so the
embedding keeps where on the body a colour is, and projects the concatenation to
``dim``. Only training and ONNX export need this module; the descriptor runs the
exported graph on onnxruntime (mpf.perception.onnx_descriptor).
"""
from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

WIDTHS = (24, 48, 96, 192)
"""Channels after the stem and after each of the three downsampling stages."""
PARTS = 4
"""Horizontal stripes pooled besides the global average."""
EMBEDDING_DIM = 256


def _conv_bn(c_in: int, c_out: int, kernel: int, stride: int = 1, groups: int = 1,
             relu: bool = True) -> nn.Sequential:
    layers = [nn.Conv2d(c_in, c_out, kernel, stride, kernel // 2, groups=groups, bias=False),
              nn.BatchNorm2d(c_out)]
    if relu:
        layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class SeparableBlock(nn.Module):
    """3x3 depthwise conv (stride 1 or 2) + 1x1 pointwise conv, residual when shapes match."""

    def __init__(self, c_in: int, c_out: int, stride: int):
        super().__init__()
        self.depthwise = _conv_bn(c_in, c_in, 3, stride, groups=c_in)
        self.pointwise = _conv_bn(c_in, c_out, 1, relu=False)
        self.residual = stride == 1 and c_in == c_out

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.pointwise(self.depthwise(x))
        return F.relu(x + y if self.residual else y)


class SimReidNet(nn.Module):
    """(K, 3, 128, 64) normalised crops -> (K, dim) BN-neck embeddings.

    ``features(x)`` also returns the pre-BN projection.
    """

    def __init__(self, dim: int = EMBEDDING_DIM, widths: tuple[int, ...] = WIDTHS,
                 parts: int = PARTS):
        super().__init__()
        a, b, c, d = widths
        self.trunk = nn.Sequential(
            _conv_bn(3, a, 3, stride=2),
            SeparableBlock(a, b, 2), SeparableBlock(b, b, 1),
            SeparableBlock(b, c, 2), SeparableBlock(c, c, 1),
            SeparableBlock(c, d, 2), SeparableBlock(d, d, 1))
        self.parts = parts
        self.project = nn.Linear(d * (parts + 1), dim, bias=False)
        self.neck = nn.BatchNorm1d(dim)
        self.dim = dim

    def features(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(pre-BN projection, BN-neck embedding), each (K, dim)."""
        fmap = self.trunk(x)
        pooled = torch.cat([fmap.mean(dim=(2, 3)),
                            F.adaptive_avg_pool2d(fmap, (self.parts, 1)).flatten(1)], dim=1)
        raw = self.project(pooled)
        return raw, self.neck(raw)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.features(x)[1]


class Normalised(nn.Module):
    """``net`` followed by L2 normalisation of each row: what the ONNX graph computes."""

    def __init__(self, net: nn.Module):
        super().__init__()
        self.net = net

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.normalize(self.net(x), dim=1)

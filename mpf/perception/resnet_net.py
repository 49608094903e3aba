"""DeepSORT-style small ResNet re-id trunk in torch.nn (64-128-256-512 channels).

Stem: 3x3 conv (3 -> 64, with bias) + BN + ReLU + 3x3 stride-2 max-pool; four stages
of two basic residual blocks (64, 128, 256, 512 channels; stages 2-4 start with
stride 2 and a 1x1 conv + BN shortcut); global average pooling gives 512-d. For a
64 x 128 (w x h) crop the last map is 4 x 8, as in the reference network. Parameter
names (``conv.0``, ``layer1.0.conv1``, ``layer2.0.downsample.0``, ...) follow the public
deep_sort_pytorch checkpoints; their identity-classifier head (``classifier.*``) is
not part of this trunk.
"""
from __future__ import annotations

import torch
from torch import nn

STAGE_CHANNELS = (64, 128, 256, 512)
BLOCKS_PER_STAGE = 2


class BasicBlock(nn.Module):
    """Two 3x3 conv + BN with a ReLU between; identity or 1x1 conv + BN shortcut."""

    def __init__(self, c_in: int, c_out: int, stride: int):
        super().__init__()
        self.conv1 = nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(c_out)
        self.conv2 = nn.Conv2d(c_out, c_out, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(c_out)
        self.downsample = (nn.Sequential(nn.Conv2d(c_in, c_out, 1, stride, bias=False), nn.BatchNorm2d(c_out))
                           if stride != 1 or c_in != c_out else None)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.bn2(self.conv2(torch.relu(self.bn1(self.conv1(x)))))
        shortcut = x if self.downsample is None else self.downsample(x)
        return torch.relu(shortcut + y)


def _stage(c_in: int, c_out: int, stride: int) -> nn.Sequential:
    return nn.Sequential(BasicBlock(c_in, c_out, stride),
                         *(BasicBlock(c_out, c_out, 1) for _ in range(BLOCKS_PER_STAGE - 1)))


class DeepSortResNetTrunk(nn.Module):
    """(K, 3, H, W) ImageNet-normalised RGB -> (K, 512) globally average-pooled features."""

    def __init__(self):
        super().__init__()
        c1, c2, c3, c4 = STAGE_CHANNELS
        self.conv = nn.Sequential(nn.Conv2d(3, c1, 3, 1, 1), nn.BatchNorm2d(c1),
                                  nn.ReLU(inplace=True), nn.MaxPool2d(3, 2, padding=1))
        self.layer1 = _stage(c1, c1, 1)
        self.layer2 = _stage(c1, c2, 2)
        self.layer3 = _stage(c2, c3, 2)
        self.layer4 = _stage(c3, c4, 2)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.layer4(self.layer3(self.layer2(self.layer1(self.conv(x)))))
        return x.mean(dim=(2, 3))

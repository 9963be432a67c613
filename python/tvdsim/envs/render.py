"""A top-down view of a run drawn with numpy alone (no GPU, no drawing library): the path to
follow, the car's trace and outline, and the reference the agent is asked to track.

Pixels are an ``(height, width, 3)`` uint8 array. World coordinates are the engine's ISO frame
(x forward from the start, y to the left, metres); the view maps a window of the world onto the
image with x to the right and y up.
"""

from __future__ import annotations

import numpy as np

BACKGROUND = (236, 236, 230)
GRID = (222, 222, 214)
PATH = (70, 110, 200)
REFERENCE = (40, 170, 80)
TRACE = (200, 60, 50)
CAR = (30, 30, 30)
CONE = (245, 130, 20)
CONE_DOWN = (160, 20, 160)


class View:
    """A window of the world, ``centre_m`` +/- half the image over ``px_per_m``, on an image."""

    def __init__(self, width_px: int, height_px: int, centre_m, px_per_m: float):
        self.width = int(width_px)
        self.height = int(height_px)
        self.cx, self.cy = float(centre_m[0]), float(centre_m[1])
        self.scale = float(px_per_m)

    def to_px(self, xy_m) -> np.ndarray:
        """World points (..., 2) to pixel coordinates (..., 2) as (column, row) floats."""
        xy = np.asarray(xy_m, dtype=np.float64)
        col = (xy[..., 0] - self.cx) * self.scale + 0.5 * self.width
        row = 0.5 * self.height - (xy[..., 1] - self.cy) * self.scale
        return np.stack([col, row], axis=-1)

    def blank(self) -> np.ndarray:
        """The background with a grid line every 5 m."""
        img = np.empty((self.height, self.width, 3), dtype=np.uint8)
        img[:] = BACKGROUND
        step_m = 5.0
        half_w = 0.5 * self.width / self.scale
        half_h = 0.5 * self.height / self.scale
        for x in np.arange(np.floor((self.cx - half_w) / step_m) * step_m, self.cx + half_w, step_m):
            col = int(round((x - self.cx) * self.scale + 0.5 * self.width))
            if 0 <= col < self.width:
                img[:, col] = GRID
        for y in np.arange(np.floor((self.cy - half_h) / step_m) * step_m, self.cy + half_h, step_m):
            row = int(round(0.5 * self.height - (y - self.cy) * self.scale))
            if 0 <= row < self.height:
                img[row, :] = GRID
        return img


def _plot(img: np.ndarray, cols: np.ndarray, rows: np.ndarray, color, radius: int) -> None:
    """Sets the pixels within a square of `radius` around each (col, row)."""
    h, w = img.shape[:2]
    c = np.rint(cols).astype(np.int64)
    r = np.rint(rows).astype(np.int64)
    for dr in range(-radius, radius + 1):
        for dc in range(-radius, radius + 1):
            cc, rr = c + dc, r + dr
            ok = (cc >= 0) & (cc < w) & (rr >= 0) & (rr < h)
            img[rr[ok], cc[ok]] = color


def polyline(img: np.ndarray, view: View, xy_m, color, width_px: int = 1) -> None:
    """A polyline through world points `xy_m` (n, 2)."""
    xy = np.asarray(xy_m, dtype=np.float64)
    if xy.ndim != 2 or len(xy) < 2:
        return
    px = view.to_px(xy)
    seg = px[1:] - px[:-1]
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    # Half a pixel between the drawn points, so the line has no gaps.
    counts = np.maximum(1, np.ceil(lengths * 2.0).astype(np.int64))
    # Segments far off the image are skipped: a long trace seen through a small window.
    lo = np.minimum(px[1:], px[:-1])
    hi = np.maximum(px[1:], px[:-1])
    visible = (hi[:, 0] >= -2) & (lo[:, 0] <= view.width + 2) & (hi[:, 1] >= -2) & (lo[:, 1] <= view.height + 2)
    if not visible.any():
        return
    seg, counts, start = seg[visible], counts[visible], px[:-1][visible]
    idx = np.repeat(np.arange(len(counts)), counts)
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    u = offsets / counts[idx]
    pts = start[idx] + seg[idx] * u[:, None]
    _plot(img, pts[:, 0], pts[:, 1], color, max(0, (width_px - 1) // 2))


def disc(img: np.ndarray, view: View, centre_m, radius_m: float, color, min_radius_px: float = 1.5) -> None:
    """A filled circle of `radius_m` (at least `min_radius_px` so it stays visible)."""
    c = view.to_px(centre_m)
    r = max(radius_m * view.scale, min_radius_px)
    c0, c1 = int(np.floor(c[0] - r)), int(np.ceil(c[0] + r))
    r0, r1 = int(np.floor(c[1] - r)), int(np.ceil(c[1] + r))
    c0, r0 = max(c0, 0), max(r0, 0)
    c1, r1 = min(c1, view.width - 1), min(r1, view.height - 1)
    if c0 > c1 or r0 > r1:
        return
    cols, rows = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
    inside = (cols - c[0]) ** 2 + (rows - c[1]) ** 2 <= r * r
    img[rows[inside], cols[inside]] = color


def convex_polygon(img: np.ndarray, view: View, corners_m, color) -> None:
    """A filled convex polygon through world corners `corners_m` (n, 2), in either winding."""
    p = view.to_px(corners_m)
    c0, c1 = int(np.floor(p[:, 0].min())), int(np.ceil(p[:, 0].max()))
    r0, r1 = int(np.floor(p[:, 1].min())), int(np.ceil(p[:, 1].max()))
    c0, r0 = max(c0, 0), max(r0, 0)
    c1, r1 = min(c1, view.width - 1), min(r1, view.height - 1)
    if c0 > c1 or r0 > r1:
        return
    cols, rows = np.meshgrid(np.arange(c0, c1 + 1) + 0.5, np.arange(r0, r1 + 1) + 0.5)
    sides = []
    for k in range(len(p)):
        a, b = p[k], p[(k + 1) % len(p)]
        sides.append((b[0] - a[0]) * (rows - a[1]) - (b[1] - a[1]) * (cols - a[0]))
    sides = np.stack(sides)
    inside = np.all(sides >= 0, axis=0) | np.all(sides <= 0, axis=0)
    img[(rows[inside] - 0.5).astype(np.int64), (cols[inside] - 0.5).astype(np.int64)] = color


def car_outline_m(x_m: float, y_m: float, heading_rad: float, front_m: float, rear_m: float, half_width_m: float) -> np.ndarray:
    """The four corners (world, m) of the car's rectangle around its CG."""
    body = np.array(
        [[front_m, half_width_m], [front_m, -half_width_m], [-rear_m, -half_width_m], [-rear_m, half_width_m]]
    )
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    rot = np.array([[c, -s], [s, c]])
    return body @ rot.T + np.array([x_m, y_m])


GHOST = (150, 215, 160)


def draw_car(img: np.ndarray, view: View, x_m: float, y_m: float, heading_rad: float, outline,
             body=CAR) -> None:
    """The car's outline (in `body`'s colour) with a light mark at its front."""
    front, rear, half = outline
    convex_polygon(img, view, car_outline_m(x_m, y_m, heading_rad, front, rear, half), body)
    # the front half metre, a little narrower
    nose = car_outline_m(x_m, y_m, heading_rad, front, -(front - 0.5), 0.7 * half)
    convex_polygon(img, view, nose, (250, 220, 60))

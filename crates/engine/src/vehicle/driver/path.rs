//! A target path: a polyline in the ISO world frame (x forward from the start, y to the left),
//! open or closed, with the projection of a point onto it and the point a given arc length ahead.

use serde::Serialize;

/// The projection of a point onto a [`TargetPath`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Arc length along the path of the nearest point (m, from the path's first point).
    pub s_m: f64,
    /// The nearest point on the path (m, world).
    pub xy_m: [f64; 2],
    /// Signed distance of the point from the path (m, positive when the point lies to the left
    /// of the path's direction).
    pub lateral_error_m: f64,
}

/// A polyline path. A closed path (a circle) joins its last point back to its first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetPath {
    /// The vertices (m, world ISO x and y).
    pub points: Vec<[f64; 2]>,
    /// Whether the last vertex joins back to the first.
    pub closed: bool,
    /// Arc length at each vertex (m), and the total at the end (one more than `points` when
    /// closed).
    cumulative_m: Vec<f64>,
}

impl TargetPath {
    /// A path through `points` (at least two, consecutive points distinct).
    pub fn new(points: Vec<[f64; 2]>, closed: bool) -> Self {
        let n = points.len();
        let segments = if closed { n } else { n.saturating_sub(1) };
        let mut cumulative_m = Vec::with_capacity(segments + 1);
        cumulative_m.push(0.0);
        for k in 0..segments {
            let (a, b) = (points[k], points[(k + 1) % n]);
            let last = *cumulative_m.last().unwrap_or(&0.0);
            cumulative_m.push(last + (b[0] - a[0]).hypot(b[1] - a[1]));
        }
        Self {
            points,
            closed,
            cumulative_m,
        }
    }

    /// A circle of `radius_m` through `start` tangent there to the heading `heading_rad`, turning
    /// left (`sign` = +1, counter-clockwise) or right (-1), as `segments` chords (the chord error
    /// is `R (1 - cos(pi / segments))`: 0.4 mm for 40 m and 720 chords).
    pub fn circle(
        start: [f64; 2],
        heading_rad: f64,
        radius_m: f64,
        sign: f64,
        segments: usize,
    ) -> Self {
        // The centre lies to the left of the heading for a left turn.
        let (sh, ch) = heading_rad.sin_cos();
        let centre = [
            start[0] - sign * radius_m * sh,
            start[1] + sign * radius_m * ch,
        ];
        let phi0 = (start[1] - centre[1]).atan2(start[0] - centre[0]);
        let points = (0..segments)
            .map(|k| {
                let phi = phi0 + sign * std::f64::consts::TAU * k as f64 / segments as f64;
                [
                    centre[0] + radius_m * phi.cos(),
                    centre[1] + radius_m * phi.sin(),
                ]
            })
            .collect();
        Self::new(points, true)
    }

    /// Total length (m).
    pub fn length_m(&self) -> f64 {
        *self.cumulative_m.last().unwrap_or(&0.0)
    }

    fn segment_count(&self) -> usize {
        self.cumulative_m.len() - 1
    }

    fn segment(&self, k: usize) -> ([f64; 2], [f64; 2]) {
        let n = self.points.len();
        (self.points[k], self.points[(k + 1) % n])
    }

    /// The nearest point of the path to `p` (the first of equally near ones); `None` for a path
    /// of fewer than two points.
    pub fn project(&self, p: [f64; 2]) -> Option<PathPoint> {
        let mut best: Option<(f64, PathPoint)> = None;
        for k in 0..self.segment_count() {
            let (a, b) = self.segment(k);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            if len2 <= 0.0 {
                continue;
            }
            let u = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0);
            let q = [a[0] + u * d[0], a[1] + u * d[1]];
            let dist2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
            if best.as_ref().is_none_or(|(b2, _)| dist2 < *b2) {
                // Left of the segment's direction: positive cross product.
                let cross = d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0]);
                let len = len2.sqrt();
                best = Some((
                    dist2,
                    PathPoint {
                        s_m: self.cumulative_m[k] + u * len,
                        xy_m: q,
                        lateral_error_m: cross / len,
                    },
                ));
            }
        }
        best.map(|(_, p)| p)
    }

    /// The point at arc length `s_m` (wrapped on a closed path; held at the ends of an open one,
    /// and continued straight along the last segment past its end).
    pub fn point_at(&self, s_m: f64) -> [f64; 2] {
        let total = self.length_m();
        let m = self.segment_count();
        if m == 0 || total <= 0.0 {
            return self.points.first().copied().unwrap_or([0.0, 0.0]);
        }
        let s = if self.closed {
            s_m.rem_euclid(total)
        } else {
            s_m.max(0.0)
        };
        let k = (self.cumulative_m.partition_point(|&c| c <= s).max(1) - 1).min(m - 1);
        let (a, b) = self.segment(k);
        let len = self.cumulative_m[k + 1] - self.cumulative_m[k];
        let u = if len > 0.0 {
            (s - self.cumulative_m[k]) / len
        } else {
            0.0
        };
        [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]
    }
}

//! The ISO 3888-2:2011 obstacle-avoidance course (the severe lane change, part 2): its lanes from
//! the vehicle width, the cones that mark them, the centre line the driver follows, and whether
//! the car's outline touches a cone.
//!
//! Lanes (ISO 3888-2:2011, Table 1; W = the vehicle's width), in order along x from the entry
//! gate at `approach_m` from the start point:
//!
//! | section | length | width |
//! |---|---|---|
//! | 1, entry lane | 12 m | 1.1 W + 0.25 m |
//! | 2, gap | 13.5 m | |
//! | 3, side lane, 1 m to the left of lane 1 | 11 m | W + 1 m |
//! | 4, gap | 12.5 m | |
//! | 5, exit lane | 12 m | 1.3 W + 0.25 m, at least 3 m |
//!
//! Lane 1 is centred on the start line (y = 0, where the car starts); lane 3's right edge lies
//! 1 m left of lane 1's left edge (the standard's lateral offset); lane 5 shares lane 1's right
//! edge (the standard's figure lines the entry and exit lanes up on the side away from the
//! swerve). W is the car's width over the tires, `track_m` plus the tire's section width (the
//! body shell, `vehicle::BODY_HALF_EXTENTS`, is narrower).
//!
//! Cones: traffic cones with a round base of [`CONE_RADIUS_M`]; each lane edge carries cones
//! from its start to its end at most [`CONE_SPACING_M`] apart, with their inner faces on the
//! lane edge, so the clear width between cones is the table's width. A cone is down when the
//! car's outline (a rectangle around the body and the tires: [`CarOutline`]) overlaps its base.

use serde::Serialize;

use super::maneuvers::DoubleLaneChange;
use crate::vehicle::TargetPath;

/// A traffic cone's base radius (m): a 0.30 m base (choice: the common 450-500 mm road cone).
pub const CONE_RADIUS_M: f64 = 0.15;
/// Largest distance between cones along a lane edge (m; choice: 3 m, so a lane of 11-12 m has
/// five cones a side).
pub const CONE_SPACING_M: f64 = 3.0;

/// Which lane edge a cone marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The lane's left edge (larger y).
    Left,
    /// The lane's right edge.
    Right,
}

/// One cone of the course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cone {
    /// Its number in the course (0-based, in course order: lane by lane, left edge then right,
    /// along x).
    pub id: usize,
    /// The lane it marks: 1 (entry), 3 (side) or 5 (exit).
    pub lane: u8,
    /// Which edge of the lane.
    pub side: Side,
    /// Centre of its base (m, world ISO x and y).
    pub xy_m: [f64; 2],
}

/// One lane of the course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lane {
    /// 1, 3 or 5.
    pub lane: u8,
    /// Start and end along x (m, world).
    pub x_m: [f64; 2],
    /// Right and left edge (m, world y).
    pub y_m: [f64; 2],
}

/// The car's outline on the ground: a rectangle in the body frame (x forward, y left) around the
/// CG.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CarOutline {
    /// Front edge ahead of the CG (m).
    pub front_m: f64,
    /// Rear edge behind the CG (m, positive).
    pub rear_m: f64,
    /// Half the width (m).
    pub half_width_m: f64,
}

impl CarOutline {
    /// Whether the outline, with its CG at `cg_m` and heading `heading_rad`, overlaps a circle
    /// of `radius_m` at `centre_m` (the closest point of the rectangle to the centre).
    pub fn touches(
        &self,
        cg_m: [f64; 2],
        heading_rad: f64,
        centre_m: [f64; 2],
        radius_m: f64,
    ) -> bool {
        let (sh, ch) = heading_rad.sin_cos();
        let (dx, dy) = (centre_m[0] - cg_m[0], centre_m[1] - cg_m[1]);
        let x = ch * dx + sh * dy;
        let y = -sh * dx + ch * dy;
        let cx = x.clamp(-self.rear_m, self.front_m);
        let cy = y.clamp(-self.half_width_m, self.half_width_m);
        (x - cx).powi(2) + (y - cy).powi(2) <= radius_m * radius_m
    }
}

/// The laid-out course: lanes, cones, the driver's centre line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Course {
    /// The vehicle width W the lanes are sized for (m).
    pub vehicle_width_m: f64,
    /// Lanes 1, 3, 5.
    pub lanes: [Lane; 3],
    /// Every cone, in course order.
    pub cones: Vec<Cone>,
    /// The centre line the driver follows: straight to lane 1, through each lane's centre,
    /// half-cosine swerves across the gaps, straight on past lane 5.
    pub path: TargetPath,
    /// x of the entry gate (lane 1's start), where the throttle is released (m).
    pub entry_gate_x_m: f64,
    /// x of the exit gate (lane 5's end, m).
    pub exit_gate_x_m: f64,
}

/// Lengths of sections 1..5 (m, ISO 3888-2 Table 1).
const SECTIONS_M: [f64; 5] = [12.0, 13.5, 11.0, 12.5, 12.0];
/// Lane 3's lateral offset from lane 1 (m).
const OFFSET_M: f64 = 1.0;

impl Course {
    /// The course for a car of width `vehicle_width_m` (m).
    pub fn iso_3888_2(k: &DoubleLaneChange, vehicle_width_m: f64) -> Self {
        let w = vehicle_width_m;
        let w1 = 1.1 * w + 0.25;
        let w3 = w + 1.0;
        let w5 = (1.3 * w + 0.25).max(3.0);
        let x0 = k.approach_m;
        let mut x = x0;
        let mut starts = [0.0; 5];
        for (i, len) in SECTIONS_M.iter().enumerate() {
            starts[i] = x;
            x += len;
        }
        let exit = x;
        let y1 = [-0.5 * w1, 0.5 * w1];
        let y3 = [y1[1] + OFFSET_M, y1[1] + OFFSET_M + w3];
        let y5 = [y1[0], y1[0] + w5];
        let lane = |lane, i: usize, y_m| Lane {
            lane,
            x_m: [starts[i], starts[i] + SECTIONS_M[i]],
            y_m,
        };
        let lanes = [lane(1, 0, y1), lane(3, 2, y3), lane(5, 4, y5)];
        let mut cones = Vec::new();
        for l in &lanes {
            let len = l.x_m[1] - l.x_m[0];
            let n = (len / CONE_SPACING_M).ceil() as usize;
            for (side, y) in [
                (Side::Left, l.y_m[1] + CONE_RADIUS_M),
                (Side::Right, l.y_m[0] - CONE_RADIUS_M),
            ] {
                for j in 0..=n {
                    cones.push(Cone {
                        id: cones.len(),
                        lane: l.lane,
                        side,
                        xy_m: [l.x_m[0] + len * j as f64 / n as f64, y],
                    });
                }
            }
        }
        let centre = |l: &Lane| 0.5 * (l.y_m[0] + l.y_m[1]);
        let (c1, c3, c5) = (centre(&lanes[0]), centre(&lanes[1]), centre(&lanes[2]));
        // The centre line, sampled every 0.5 m (the half-cosine's chord error is below 1 mm):
        // held in each lane, a half-cosine across each gap.
        let step = 0.5;
        let end = exit + 200.0;
        let blend = |x: f64, xa: f64, xb: f64, ya: f64, yb: f64| {
            let u = ((x - xa) / (xb - xa)).clamp(0.0, 1.0);
            ya + (yb - ya) * 0.5 * (1.0 - (std::f64::consts::PI * u).cos())
        };
        let lead = k.path_lead_m;
        let y_at = |x: f64| {
            if x < starts[1] - lead {
                c1
            } else if x < starts[2] + lead {
                blend(x, starts[1] - lead, starts[2] + lead, c1, c3)
            } else if x < starts[3] - lead {
                c3
            } else if x < starts[4] + lead {
                blend(x, starts[3] - lead, starts[4] + lead, c3, c5)
            } else {
                c5
            }
        };
        let n = (end / step).ceil() as usize;
        let points = (0..=n)
            .map(|i| {
                let x = i as f64 * step;
                [x, y_at(x)]
            })
            .collect();
        Self {
            vehicle_width_m: w,
            lanes,
            cones,
            path: TargetPath::new(points, false),
            entry_gate_x_m: x0,
            exit_gate_x_m: exit,
        }
    }

    /// The ids of the cones the outline touches at this pose.
    pub fn touched<'a>(
        &'a self,
        outline: &'a CarOutline,
        cg_m: [f64; 2],
        heading_rad: f64,
    ) -> impl Iterator<Item = usize> + 'a {
        // Only cones within reach of the CG (the outline's circumscribed radius).
        let reach = outline
            .front_m
            .max(outline.rear_m)
            .hypot(outline.half_width_m)
            + CONE_RADIUS_M;
        self.cones
            .iter()
            .filter(move |c| {
                (c.xy_m[0] - cg_m[0]).abs() <= reach
                    && outline.touches(cg_m, heading_rad, c.xy_m, CONE_RADIUS_M)
            })
            .map(|c| c.id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_follow_the_standards_table_for_the_cars_width() {
        let c = Course::iso_3888_2(&DoubleLaneChange::default(), 2.0);
        let width = |l: &Lane| l.y_m[1] - l.y_m[0];
        assert!((width(&c.lanes[0]) - 2.45).abs() < 1e-12);
        assert!((width(&c.lanes[1]) - 3.0).abs() < 1e-12);
        // 1.3 W + 0.25 = 2.85 m: below the 3 m minimum.
        assert!((width(&c.lanes[2]) - 3.0).abs() < 1e-12);
        assert!((c.lanes[1].y_m[0] - c.lanes[0].y_m[1] - 1.0).abs() < 1e-12);
        assert!((c.exit_gate_x_m - c.entry_gate_x_m - 61.0).abs() < 1e-12);
        // A wide car's exit lane is wider than 3 m.
        let c = Course::iso_3888_2(&DoubleLaneChange::default(), 2.5);
        assert!((width(&c.lanes[2]) - 3.5).abs() < 1e-12);
        // Cones: 5 a side on the 12 m and 11 m lanes, their inner faces on the lane edges.
        assert_eq!(c.cones.len(), 3 * 2 * 5);
        let first = c.cones[0];
        assert_eq!((first.lane, first.side), (1, Side::Left));
        assert!((first.xy_m[1] - CONE_RADIUS_M - c.lanes[0].y_m[1]).abs() < 1e-12);
    }

    #[test]
    fn a_car_centred_in_a_lane_touches_no_cone_and_one_across_an_edge_does() {
        let c = Course::iso_3888_2(&DoubleLaneChange::default(), 2.0);
        let car = CarOutline {
            front_m: 2.1,
            rear_m: 2.4,
            half_width_m: 1.0,
        };
        let x = c.lanes[0].x_m[0] + 6.0;
        assert_eq!(c.touched(&car, [x, 0.0], 0.0).count(), 0);
        // Its left side 0.1 m past the left cones' inner faces, right beside a cone.
        let y = c.lanes[0].y_m[1] - 1.0 + 0.1;
        let hit: Vec<_> = c.touched(&car, [c.cones[2].xy_m[0], y], 0.0).collect();
        assert_eq!(hit, vec![2]);
        // Turned 90 degrees in the lane, the car's length reaches both edges.
        assert!(
            c.touched(&car, [x, 0.0], std::f64::consts::FRAC_PI_2)
                .count()
                >= 2
        );
    }
}

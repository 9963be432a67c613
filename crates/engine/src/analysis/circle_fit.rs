//! Radius of curvature of a trajectory: an algebraic least-squares circle fit.
//!
//! Method: Taubin's fit (G. Taubin, "Estimation of planar curves, surfaces, and nonplanar space
//! curves defined by implicit equations with applications to edge and range image segmentation",
//! IEEE Trans. PAMI 13(11):1115-1138, 1991), computed as in N. Chernov, "Circular and Linear
//! Regression: Fitting Circles and Lines by Least Squares" (CRC Press, 2010), ch. 5 (algebraic circle fits), and his
//! `TaubinSVD` code: the smallest right singular vector of the centred data matrix. Unlike the Kasa
//! fit it is nearly unbiased on short, noisy arcs, and unlike the Newton-on-the-cubic variant it
//! keeps straight data straight (a vanishing circle coefficient, so a huge radius).
//!
//! Conditioning: the points are first moved to their centroid and scaled by their RMS distance from
//! it, so data kilometres from the origin, and radii from a few metres to kilometres, keep full
//! precision.

use nalgebra::DMatrix;

/// A fitted circle (m): centre, radius and the RMS of the points' radial residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre x (m).
    pub cx: f64,
    /// Centre y (m).
    pub cy: f64,
    /// Radius (m).
    pub radius: f64,
    /// RMS of the points' distances from the circle (m).
    pub rms_residual: f64,
}

/// Fits a circle to `points` (x, y in m). Returns `None` for fewer than 3 distinct points, any
/// non-finite coordinate, or (near-)collinear data: whenever the fitted radius
/// is not finite or exceeds `max_radius_m` (the caller's "this is a straight line" threshold).
pub fn fit_circle(points: &[(f64, f64)], max_radius_m: f64) -> Option<Circle> {
    if points.len() < 3
        || points
            .iter()
            .any(|&(x, y)| !(x.is_finite() && y.is_finite()))
    {
        return None;
    }
    let p0 = points[0];
    let p1 = points.iter().find(|&&p| p != p0)?;
    points.iter().find(|&&p| p != p0 && p != *p1)?;
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), &(x, y)| (sx + x, sy + y));
    let (mx, my) = (mx / n, my / n);
    // Scale: RMS distance from the centroid.
    let scale = (points
        .iter()
        .map(|&(x, y)| (x - mx).powi(2) + (y - my).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }

    // Taubin's fit as a singular value problem (Chernov 2010, `TaubinSVD`): with the centred and
    // scaled coordinates (x, y), z = x^2 + y^2 and its mean zm, the circle a z + b x + c y + d = 0
    // minimises the algebraic residual under Taubin's gradient constraint when (a', b, c) is the
    // right singular vector of [(z - zm) / (2 sqrt(zm)), x, y] for the smallest singular value,
    // with a = a' / (2 sqrt(zm)) and d = -zm a. A line is a = 0: straight data give a tiny a and a
    // huge radius, never a spurious moderate one.
    let scaled: Vec<(f64, f64)> = points
        .iter()
        .map(|&(x, y)| ((x - mx) / scale, (y - my) / scale))
        .collect();
    let zm = scaled.iter().map(|&(x, y)| x * x + y * y).sum::<f64>() / n;
    let root = 2.0 * zm.sqrt();
    let m = DMatrix::from_fn(scaled.len(), 3, |i, j| {
        let (x, y) = scaled[i];
        match j {
            0 => (x * x + y * y - zm) / root,
            1 => x,
            _ => y,
        }
    });
    let svd = m.svd(false, true);
    let v_t = svd.v_t?;
    let k = svd.singular_values.argmin().0;
    let a = v_t[(k, 0)] / root;
    let (b, c) = (v_t[(k, 1)], v_t[(k, 2)]);
    let d = -zm * a;
    let ucx = -b / (2.0 * a);
    let ucy = -c / (2.0 * a);
    let radius = scale * (b * b + c * c - 4.0 * a * d).sqrt() / (2.0 * a.abs());
    if !(radius.is_finite() && radius <= max_radius_m) {
        return None;
    }

    // Residuals in centred (unscaled) coordinates.
    let (dcx, dcy) = (scale * ucx, scale * ucy);
    let sq = points
        .iter()
        .map(|&(x, y)| (((x - mx) - dcx).hypot((y - my) - dcy) - radius).powi(2))
        .sum::<f64>();
    Some(Circle {
        cx: mx + dcx,
        cy: my + dcy,
        radius,
        rms_residual: (sq / n).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn arc(cx: f64, cy: f64, r: f64, from_deg: f64, span_deg: f64, n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|k| {
                let a = (from_deg + span_deg * k as f64 / (n - 1) as f64).to_radians();
                (cx + r * a.cos(), cy + r * a.sin())
            })
            .collect()
    }

    /// Deterministic noise in [-1, 1] (a 64-bit LCG).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[track_caller]
    fn assert_rel(got: f64, want: f64, tol: f64) {
        assert!(
            ((got - want) / want).abs() <= tol,
            "got {got}, want {want} (rel {:e})",
            ((got - want) / want).abs()
        );
    }

    #[test]
    fn exact_circles_and_arcs() {
        for r in [37.8, 1600.0] {
            for (span, n) in [(360.0, 100), (20.0, 50)] {
                for (cx, cy) in [(0.0, 0.0), (5000.0, -5000.0), (-3.0, 12.0)] {
                    let c = fit_circle(&arc(cx, cy, r, 30.0, span, n), 1e5).unwrap();
                    assert_rel(c.radius, r, 1e-6);
                    assert!((c.cx - cx).abs() < 1e-6 * r, "{c:?}");
                    assert!((c.cy - cy).abs() < 1e-6 * r, "{c:?}");
                    assert!(c.rms_residual < 1e-6 * r, "{c:?}");
                }
            }
        }
    }

    #[test]
    fn three_points_define_a_circle() {
        let c = fit_circle(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)], 10.0).unwrap();
        assert_rel(c.radius, 1.0, 1e-12);
        assert!(c.cx.abs() < 1e-12 && c.cy.abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn noisy_points() {
        let mut seed = 7;
        // Full circle, +-5 cm radial noise on 37.8 m.
        let pts: Vec<_> = arc(0.0, 0.0, 37.8, 0.0, 360.0, 400)
            .into_iter()
            .map(|(x, y)| {
                let f = 1.0 + 0.05 / 37.8 * noise(&mut seed);
                (x * f, y * f)
            })
            .collect();
        let c = fit_circle(&pts, 1e5).unwrap();
        assert!((c.radius - 37.8).abs() < 0.01, "{c:?}");
        assert!(c.rms_residual > 0.01 && c.rms_residual < 0.05, "{c:?}");

        // 60-degree arc 5 km from the origin, +-5 cm noise in x and y.
        let pts: Vec<_> = arc(5000.0, 5000.0, 37.8, 200.0, 60.0, 300)
            .into_iter()
            .map(|(x, y)| (x + 0.05 * noise(&mut seed), y + 0.05 * noise(&mut seed)))
            .collect();
        let c = fit_circle(&pts, 1e5).unwrap();
        assert!((c.radius - 37.8).abs() < 0.4, "{c:?}");

        // A 1.6 km radius over a 20-degree arc with +-10 cm noise.
        let pts: Vec<_> = arc(-5000.0, 2000.0, 1600.0, 80.0, 20.0, 500)
            .into_iter()
            .map(|(x, y)| (x + 0.1 * noise(&mut seed), y + 0.1 * noise(&mut seed)))
            .collect();
        let c = fit_circle(&pts, 1e5).unwrap();
        assert_rel(c.radius, 1600.0, 0.01);
    }

    #[test]
    fn straight_and_degenerate_data_give_none() {
        // Exactly straight, 5 km from the origin.
        let line: Vec<_> = (0..100)
            .map(|k| (5000.0 + k as f64, 5000.0 + 0.3 * k as f64))
            .collect();
        assert!(fit_circle(&line, 1e5).is_none());
        // Straight with 1 cm noise over 100 m: the fitted radius is huge.
        let mut seed = 3;
        let noisy: Vec<_> = (0..200)
            .map(|k| (k as f64 * 0.5, 0.01 * noise(&mut seed)))
            .collect();
        assert!(fit_circle(&noisy, 10_000.0).is_none());
        // A real curve, but wider than the caller's limit.
        let wide = arc(0.0, 0.0, 20_000.0, 0.0, 2.0, 50);
        assert!(fit_circle(&wide, 10_000.0).is_none());
        assert_rel(fit_circle(&wide, 1e6).unwrap().radius, 20_000.0, 1e-5);

        assert!(fit_circle(&[], 1e5).is_none());
        assert!(fit_circle(&[(0.0, 0.0), (1.0, 1.0)], 1e5).is_none());
        assert!(fit_circle(&[(2.0, 2.0); 10], 1e5).is_none());
        assert!(fit_circle(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0)], 1e5).is_none());
        assert!(fit_circle(&[(1.0, 0.0), (0.0, 1.0), (f64::NAN, 0.0)], 1e5).is_none());
        assert!(fit_circle(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)], f64::NAN).is_none());
    }

    proptest! {
        #[test]
        fn exact_arcs_recover_the_radius(
            r in 5.0f64..5000.0,
            cx in -10_000.0f64..10_000.0,
            cy in -10_000.0f64..10_000.0,
            from in 0.0f64..360.0,
            span in 20.0f64..360.0,
            n in 5usize..200,
        ) {
            let c = fit_circle(&arc(cx, cy, r, from, span, n), 1e6).unwrap();
            prop_assert!(((c.radius - r) / r).abs() < 1e-6, "{:?} vs {}", c, r);
        }

        #[test]
        fn never_panics(pts in proptest::collection::vec((-1e6f64..1e6, -1e6f64..1e6), 0..20)) {
            if let Some(c) = fit_circle(&pts, 1e9) {
                prop_assert!(c.radius.is_finite() && c.radius <= 1e9);
                prop_assert!(c.rms_residual.is_finite());
            }
        }
    }
}

//! Deterministic random draws for sweep plans, written here so that the same seed gives the same
//! draws on every machine and with every build (no crate's algorithm can change under us).
//!
//! - Generator: SplitMix64 (G. L. Steele, D. Lea, C. H. Flood, "Fast splittable pseudorandom
//!   number generators", OOPSLA 2014; the constants of S. Vigna's public-domain `splitmix64.c`).
//!   Its 64-bit output passes BigCrush; a sweep needs a few thousand draws.
//! - Uniform on [0, 1): the top 53 bits times 2^-53 (every value a multiple of 2^-53, exact).
//! - Normal: the Box-Muller transform (G. E. P. Box, M. E. Muller, Ann. Math. Stat. 29, 610,
//!   1958), `z = sqrt(-2 ln u1) cos(2 pi u2)`, one normal per pair of uniforms.
//! - The normal quantile for Latin hypercube strata: P. J. Acklam's rational approximation
//!   (relative error below 1.15e-9 over (0, 1)), as published with its coefficients.
//!
//! Integer arithmetic and IEEE +, *, /, sqrt are the same everywhere; `ln`, `exp` and `cos` come
//! from the platform's libm, which may differ in the last bit between platforms: a point's scene
//! hash then shows the difference rather than hiding it.

use std::f64::consts::PI;

/// The SplitMix64 generator.
#[derive(Debug, Clone)]
pub(super) struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from a seed; every seed (0 included) is fine.
    pub(super) fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// A generator for stream `k` of `seed`: the seed mixed with the stream number through one
    /// SplitMix64 step, so neighbouring streams do not overlap in practice.
    pub(super) fn stream(seed: u64, k: u64) -> Self {
        let mut g = Self::new(seed ^ k.wrapping_mul(0xd1b5_4a32_d192_ed03));
        Self::new(g.next_u64())
    }

    /// The next 64 random bits.
    pub(super) fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1).
    pub(super) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on [0, n), by Lemire's multiply-shift (bias below n / 2^64: negligible here).
    pub(super) fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// A standard normal draw (Box-Muller).
    pub(super) fn normal(&mut self) -> f64 {
        // 1 - u lies in (0, 1]: the logarithm stays finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    /// A permutation of 0..n (Fisher-Yates, Durstenfeld's in-place form).
    pub(super) fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i + 1);
            p.swap(i, j);
        }
        p
    }
}

/// The standard normal quantile (inverse CDF) at `p` in (0, 1), Acklam's algorithm.
pub(super) fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_outputs() {
        // The first outputs of Vigna's splitmix64.c from state 0, the test vector its ports quote.
        let mut g = SplitMix64::new(0);
        let got: Vec<u64> = (0..3).map(|_| g.next_u64()).collect();
        assert_eq!(
            got,
            [
                0xe220_a839_7b1d_cdaf,
                0x6e78_9e6a_a1b9_65f4,
                0x06c4_5d18_8009_454f
            ]
        );
    }

    #[test]
    fn uniforms_stay_in_the_unit_interval_and_fill_it() {
        let mut g = SplitMix64::new(7);
        let u: Vec<f64> = (0..10_000).map(|_| g.uniform()).collect();
        assert!(u.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        // Standard error of the mean: sqrt(1/12 / 10000) = 0.0029; 4 of them.
        assert!((mean - 0.5).abs() < 0.012, "{mean}");
    }

    #[test]
    fn the_normal_quantile_hits_known_values() {
        // Phi^-1(0.975) = 1.959963985 (tables), Phi^-1(0.5) = 0, Phi^-1(0.001) = -3.090232306.
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!(normal_quantile(0.5).abs() < 1e-12);
        assert!((normal_quantile(0.001) + 3.090_232_306).abs() < 1e-8);
    }

    #[test]
    fn a_permutation_holds_every_index_once() {
        let mut p = SplitMix64::new(3).permutation(50);
        p.sort_unstable();
        assert_eq!(p, (0..50).collect::<Vec<_>>());
    }
}

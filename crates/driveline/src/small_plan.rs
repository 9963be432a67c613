//! What the small step ([`super::small_step`]) keeps of a network between steps: the limits of
//! its fixed-size buffers ([`fits`]), the network's structure copied once ([`Structure`]), and
//! per stuck set a plan of G's entries ([`Plan`]), so that a solve writes the few entries of G
//! from the plan instead of walking the network's rows.
//!
//! A plan depends only on the structure and the stuck set (and which shafts are massless), and
//! the structure only changes by rows and elements being added (`Network::add_*`; the fields are
//! private to the driveline), so a copy whose counts still match the network's is the network's
//! structure (the tests check it every step, [`Structure::matches`]).

use super::lu::for_each_bit;
use super::network::Network;

/// Most shafts a network may have for this step: the car's largest driveline (a TVD with the
/// powertrain behind a propshaft and both front wheels) has 13.
pub(super) const MAX_SHAFTS: usize = 16;
/// Most rows of G (ideal constraints plus every friction element stuck): the car's largest has
/// 5 + 2 = 7.
pub(super) const MAX_ROWS: usize = 16;
/// Most friction elements: the TVDs have 2.
pub(super) const MAX_FRICTION: usize = 8;

/// Whether `net` fits the fixed-size buffers (and names only its own shafts: a network that
/// does not takes the general step, which refuses it as it always did).
pub(super) fn fits(net: &Network) -> bool {
    let n = net.shafts.len();
    n <= MAX_SHAFTS
        && net.friction.len() <= MAX_FRICTION
        && net.constraints.len() + net.friction.len() <= MAX_ROWS
        && net.constraints.iter().map(|c| c.terms.len()).sum::<usize>() <= MAX_TERMS
        && net
            .constraints
            .iter()
            .all(|c| c.terms.iter().all(|&(s, _)| s.0 < n))
        && net
            .friction
            .iter()
            .all(|f| f.a.0 < n && f.b.is_none_or(|b| b.0 < n))
}

/// Most terms of all ideal constraint rows together (the car's Rav-TVD has 11).
const MAX_TERMS: usize = 32;
/// Stuck sets whose plans are kept: a TVD's two elements have four.
pub(super) const PLANS: usize = 8;

/// What the KKT solve reads of the network's structure, copied once: the ideal rows' terms
/// (flattened, in order) and the friction elements' shafts. Copied again whenever the network's
/// counts change (its rows and elements are only ever added, by `add_*`), so a network changed
/// after its first step gets new plans, never stale ones (the tests check every step against
/// the network itself, `Structure::matches`).
#[derive(Debug, Clone, Default)]
pub(super) struct Structure {
    /// Shaft count; 0 before the first step.
    pub(super) n: usize,
    /// Ideal constraint rows.
    pub(super) mc: usize,
    /// Friction elements.
    pub(super) nf: usize,
    /// Row `r`'s terms are `row_end[r - 1]..row_end[r]` of `shaft` and `coeff`.
    pub(super) row_end: [usize; MAX_ROWS],
    pub(super) shaft: [usize; MAX_TERMS],
    pub(super) coeff: [f64; MAX_TERMS],
    /// Each friction element's shafts `a` and `b`.
    pub(super) friction_a: [usize; MAX_FRICTION],
    pub(super) friction_b: [Option<usize>; MAX_FRICTION],
}

impl Structure {
    /// Whether this is `net`'s structure, every coefficient to the bit.
    #[cfg(test)]
    pub(super) fn matches(&self, net: &Network) -> bool {
        if self.n != net.shafts.len()
            || self.mc != net.constraints.len()
            || self.nf != net.friction.len()
        {
            return false;
        }
        let mut from = 0;
        for (c, &to) in net.constraints.iter().zip(&self.row_end) {
            if c.terms.len() != to - from {
                return false;
            }
            for (&(s, k), t) in c.terms.iter().zip(from..to) {
                if s.0 != self.shaft[t] || k.to_bits() != self.coeff[t].to_bits() {
                    return false;
                }
            }
            from = to;
        }
        net.friction
            .iter()
            .enumerate()
            .all(|(k, f)| f.a.0 == self.friction_a[k] && f.b.map(|b| b.0) == self.friction_b[k])
    }

    /// `net`'s structure (which [`fits`]).
    pub(super) fn of(net: &Network) -> Self {
        let mut st = Self {
            n: net.shafts.len(),
            mc: net.constraints.len(),
            nf: net.friction.len(),
            ..Self::default()
        };
        let mut t = 0;
        for (r, c) in net.constraints.iter().enumerate() {
            for &(s, k) in &c.terms {
                st.shaft[t] = s.0;
                st.coeff[t] = k;
                t += 1;
            }
            st.row_end[r] = t;
        }
        for (k, f) in net.friction.iter().enumerate() {
            st.friction_a[k] = f.a.0;
            st.friction_b[k] = f.b.map(|b| b.0);
        }
        st
    }
}

/// What one stuck set's KKT solves share, worked out once from the [`Structure`]: G's entries
/// per shaft, summed as the general assembly sums them, and the massless shafts.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    /// Whether the plan was made (for the current structure).
    pub(super) made: bool,
    /// Its key: the stuck elements and the massless shafts (bit masks).
    pub(super) stuck_mask: u64,
    pub(super) massless_mask: u64,
    /// Rows of G (ideal, then the stuck elements') and unknowns of the reduced system.
    pub(super) m: usize,
    pub(super) q: usize,
    /// Per shaft, the rows of G that name it in increasing order, their entries and count.
    pub(super) row: [[u8; MAX_ROWS]; MAX_SHAFTS],
    pub(super) g: [[f64; MAX_ROWS]; MAX_SHAFTS],
    pub(super) len: [u8; MAX_SHAFTS],
    /// Every entry of G is finite.
    pub(super) g_finite: bool,
    /// The massless shafts in network order, and their count.
    pub(super) massless: [usize; MAX_SHAFTS],
    pub(super) massless_len: usize,
}

impl Default for Plan {
    fn default() -> Self {
        Self {
            made: false,
            stuck_mask: 0,
            massless_mask: 0,
            m: 0,
            q: 0,
            row: [[0; MAX_ROWS]; MAX_SHAFTS],
            g: [[0.0; MAX_ROWS]; MAX_SHAFTS],
            len: [0; MAX_SHAFTS],
            g_finite: true,
            massless: [0; MAX_SHAFTS],
            massless_len: 0,
        }
    }
}

impl Plan {
    /// The plan for the elements `stuck` held and the shafts `massless_mask` massless.
    pub(super) fn make(
        &mut self,
        st: &Structure,
        stuck: &[usize],
        stuck_mask: u64,
        massless_mask: u64,
    ) {
        let (n, mc) = (st.n, st.mc);
        let m = mc + stuck.len();
        // G by shaft, each entry summed with `+=` from +0 over the row's terms in their order,
        // as `Network::assemble_sparse` (and the dense assembly) sum it.
        let mut g = [[0.0_f64; MAX_ROWS]; MAX_SHAFTS];
        let mut rows_of = [0u64; MAX_SHAFTS];
        let mut add = |r: usize, shaft: usize, coeff: f64| {
            g[shaft][r] += coeff;
            rows_of[shaft] |= 1u64 << r;
        };
        let mut from = 0;
        for r in 0..mc {
            for t in from..st.row_end[r] {
                add(r, st.shaft[t], st.coeff[t]);
            }
            from = st.row_end[r];
        }
        for (j, &k) in stuck.iter().enumerate() {
            add(mc + j, st.friction_a[k], 1.0);
            if let Some(b) = st.friction_b[k] {
                add(mc + j, b, -1.0);
            }
        }
        self.g_finite = g.iter().flatten().all(|v| v.is_finite());
        for i in 0..n {
            let mut len = 0;
            for_each_bit(rows_of[i], |r| {
                self.row[i][len] = r as u8;
                self.g[i][len] = g[i][r];
                len += 1;
            });
            self.len[i] = len as u8;
        }
        self.massless_len = 0;
        for_each_bit(massless_mask, |i| {
            self.massless[self.massless_len] = i;
            self.massless_len += 1;
        });
        self.m = m;
        self.q = m + self.massless_len;
        self.stuck_mask = stuck_mask;
        self.massless_mask = massless_mask;
        self.made = true;
    }
}

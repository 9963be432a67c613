//! The contact's golden numbers. `tests/golden/contact_grid.txt` (in this crate) holds, as exact
//! f64 bit patterns, what the tire contact gives over a grid of inputs: one wheel's tick through
//! [`TireModel`] and [`PreparedContact`], and the steady-state [`combined_forces_scaled`] below
//! it. [`the_contact_gives_the_golden_numbers_bit_for_bit`] evaluates the live code over the same
//! grid and compares every number with the file's: the numbers pin the contact's outputs, so a
//! change meant to leave the physics alone (an optimisation, a refactoring) must leave every bit
//! of them as it is. A deliberate change of the physics rewrites the file with
//!
//! ```text
//! TVDSIM_REGENERATE_GOLDEN=1 cargo test --release -p tvdsim-tire golden
//! ```
//!
//! and its diff shows which numbers moved.

use super::*;

/// The golden file, read when the test runs (a regenerated file needs no rebuild).
const GOLDEN_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/contact_grid.txt");

/// Set to `1`, the golden test writes the live code's numbers into [`GOLDEN_FILE`] instead of
/// comparing with it.
const REGENERATE_VAR: &str = "TVDSIM_REGENERATE_GOLDEN";

/// The command that rewrites [`GOLDEN_FILE`].
const REGENERATE_COMMAND: &str =
    "TVDSIM_REGENERATE_GOLDEN=1 cargo test --release -p tvdsim-tire golden";

/// The effective rolling radius of every grid point, m.
const RE: f64 = 0.3;
/// The step of every grid point, s.
const DT: f64 = 0.005;

// The contact's grid, nested in this order (the last one innermost).
/// Loads as fractions of FNOMIN: none, below the relaxation floor, light to heavy.
const LOADS: [f64; 6] = [0.0, -0.1, 0.004, 0.3, 1.0, 1.9];
/// Longitudinal speeds, m/s: reversing, standstill, below VXLOW, rolling.
const SPEEDS_MPS: [f64; 5] = [-9.0, 0.0, 0.3, 2.5, 27.0];
/// `(vy_mps, camber_rad)`.
const SIDE_SLIPS: [(f64, f64); 4] = [(0.0, 0.0), (-1.4, 0.05), (0.35, -0.03), (2.0, 0.0)];
/// Slip ratios the spin is set from, on both sides of the peaks.
const SLIP_RATIOS: [f64; 5] = [-0.7, -0.04, 0.0, 0.015, 0.35];
/// Road friction scales: dry, wet, ice, none.
const ROAD_FRICTION: [f64; 4] = [1.0, 0.55, 0.1, 0.0];
/// Carcass deflections `(x, y)`, m, inside and outside the low-speed caps.
const DEFLECTIONS_M: [(f64, f64); 3] = [(0.0, 0.0), (0.004, -0.002), (-0.3, 0.2)];

// The steady-state Magic Formula's grid, nested in this order.
/// Loads as fractions of FNOMIN.
const MF_LOADS: [f64; 4] = [0.0, 0.02, 0.7, 1.6];
const MF_SLIP_RATIOS: [f64; 6] = [-0.9, -0.08, 0.0, 0.03, 0.5, f64::NAN];
const MF_SLIP_ANGLES_RAD: [f64; 5] = [-0.5, -0.05, 0.0, 0.02, 0.3];
const MF_CAMBERS_RAD: [f64; 3] = [0.0, 0.06, -0.02];
/// Shift scales: the shifts whole, faded, gone.
const MF_SHIFT_SCALES: [f64; 3] = [1.0, 0.4, 0.0];

/// The columns of a contact row.
const CONTACT_COLUMNS: [&str; 10] = [
    "predicted fx_n",
    "predicted fy_n",
    "predicted kappa",
    "alpha_rad",
    "predicted dfx_domega",
    "committed fx_n",
    "committed fy_n",
    "committed kappa",
    "deflection_x_m after the commit",
    "deflection_y_m after the commit",
];

/// The columns of a Magic Formula row, the fields of `MfForces`.
const MF_COLUMNS: [&str; 11] = [
    "fx_n",
    "fy_n",
    "fx0_n",
    "fy0_n",
    "mu_x",
    "mu_y",
    "kx_n",
    "ky_n_per_rad",
    "gxa",
    "gyk",
    "svyk_n",
];

/// The file's header; the comparison skips `#` lines, so its wording is free.
fn header() -> String {
    let list = |xs: &[f64]| {
        let xs: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
        xs.join(", ")
    };
    let pairs = |xs: &[(f64, f64)]| {
        let xs: Vec<String> = xs.iter().map(|(a, b)| format!("({a}, {b})")).collect();
        xs.join(", ")
    };
    let numbered = |names: &[&str]| {
        let lines: Vec<String> = (names.iter().enumerate())
            .map(|(i, name)| format!("#   {}. {name}", i + 1))
            .collect();
        lines.join("\n")
    };
    format!(
        "\
# Golden numbers of the tire contact (crate tvdsim-tire): what the contact gives over a grid of
# inputs, every output as its exact IEEE 754 f64 bit pattern. They pin the contact's outputs:
# the test contact::golden::the_contact_gives_the_golden_numbers_bit_for_bit evaluates the live
# code over the same grid and compares every number here bit for bit, so a change meant to leave
# the physics alone must leave them all as they are. After a deliberate change of the physics,
# regenerate the file (and read its diff) with
#
#     {REGENERATE_COMMAND}
#
# Format. Lines starting with # are comments. Every other line is a block line (a word, then the
# inputs the block's rows share, numbers as Rust prints an f64: the shortest text that parses
# back to the same bits) or a row of numbers, each the hexadecimal f64::to_bits of an output,
# 16 digits, or 0 for +0.0.
#
# `contact <set> fz <N> vx <m/s> vy <m/s> camber <rad>` blocks: one wheel's tick, with effective
# radius {RE} m and step {DT} s, at
#   fz = FNOMIN times {loads} (outermost),
#   vx in {speeds} m/s,
#   (vy, camber) in {sides} (innermost).
# Each block has {rows} rows, one per
#   slip ratio k in {kappas} (outermost),
#   road friction scale mu in {mus},
#   carcass deflection (x, y) in {states} m (innermost).
# The tick starts from that deflection, predicts at the spin omega = (vx + max(|vx|, 0.5) k) / {RE}
# and commits at omega_new = 1.01 omega + 0.3 (the driveline moves the spin within the tick).
# A row's columns, in order:
{contact_columns}
# The numbers are those of TireModel::prepare and of prepare_into (into the contact of the
# previous row: what it held must not matter), then PreparedContact::predict(omega) and
# commit(omega_new), and of TireModel::predict and TireModel::commit; predict_longitudinal(omega)
# gives the predicted (fx_n, dfx_domega); the committed dfx_domega is 0 and the committed
# alpha_rad the predicted one.
#
# `nan-spin <set> fz <N> vx <m/s> vy <m/s> deflection <x> <y>`: one row as above at a spin (old
# and new) that is not a number: zero forces, the state kept.
#
# `mf <set> fz <N>` blocks: combined_forces_scaled(set, fz, kappa, alpha, gamma, shift), the
# steady-state Magic Formula with the pure-slip shifts scaled by shift, at fz = FNOMIN times
# {mf_loads}. Each block has {mf_rows} rows, one per
#   kappa in {mf_kappas} (outermost),
#   alpha in {mf_alphas} rad,
#   gamma in {mf_gammas} rad,
#   shift in {mf_shifts} (innermost).
# A row's columns, in order, are the fields of MfForces:
{mf_columns}
#
# The coefficient sets, in this order, each with its contact blocks, then its nan-spin block,
# then its mf blocks: `default` (MfCoefficients::default(), Pacejka's 205/60R15 car tire), and
# the files Sedan_Pac02Tire.tir and mf_185_80R14.tir of tests/fixtures/tir at the workspace's
# root.
",
        loads = list(&LOADS),
        speeds = list(&SPEEDS_MPS),
        sides = pairs(&SIDE_SLIPS),
        rows = SLIP_RATIOS.len() * ROAD_FRICTION.len() * DEFLECTIONS_M.len(),
        kappas = list(&SLIP_RATIOS),
        mus = list(&ROAD_FRICTION),
        states = pairs(&DEFLECTIONS_M),
        contact_columns = numbered(&CONTACT_COLUMNS),
        mf_loads = list(&MF_LOADS),
        mf_rows = MF_SLIP_RATIOS.len()
            * MF_SLIP_ANGLES_RAD.len()
            * MF_CAMBERS_RAD.len()
            * MF_SHIFT_SCALES.len(),
        mf_kappas = list(&MF_SLIP_RATIOS),
        mf_alphas = list(&MF_SLIP_ANGLES_RAD),
        mf_gammas = list(&MF_CAMBERS_RAD),
        mf_shifts = list(&MF_SHIFT_SCALES),
        mf_columns = numbered(&MF_COLUMNS),
    )
}

/// The coefficient sets of the grid: the default (E = 0 in both weightings, no VXLOW, PEX4 = 0),
/// Chrono's Sedan PAC2002 file (PEX4 != 0, VXLOW) and an MF-Tyre 5.2 file with curved weightings
/// (REX1, REY1 != 0: the kernels' full form).
fn coefficient_sets() -> Vec<(&'static str, MfCoefficients)> {
    let file = |name: &str| {
        let path = format!(
            "{}/../../tests/fixtures/tir/{name}",
            env!("CARGO_MANIFEST_DIR")
        );
        MfCoefficients::from_tir_file(&path).unwrap()
    };
    vec![
        ("default", MfCoefficients::default()),
        ("Sedan_Pac02Tire.tir", file("Sedan_Pac02Tire.tir")),
        ("mf_185_80R14.tir", file("mf_185_80R14.tir")),
    ]
}

/// One wheel's tick at a grid point: predicted and `predict_longitudinal` at the old spin,
/// committed at the new one, and the state the commit leaves.
#[derive(Debug, Clone, Copy)]
struct Tick {
    predicted: ContactForces,
    longitudinal: (f64, f64),
    committed: ContactForces,
    state: TireState,
}

impl Tick {
    /// Every number of the tick.
    fn bits(&self) -> [u64; 14] {
        let (p, c, s) = (&self.predicted, &self.committed, &self.state);
        [
            p.fx_n,
            p.fy_n,
            p.kappa,
            p.alpha_rad,
            p.dfx_domega,
            self.longitudinal.0,
            self.longitudinal.1,
            c.fx_n,
            c.fy_n,
            c.kappa,
            c.alpha_rad,
            c.dfx_domega,
            s.deflection_x_m,
            s.deflection_y_m,
        ]
        .map(f64::to_bits)
    }

    /// The tick's row of [`CONTACT_COLUMNS`]; the numbers it leaves out are checked to be the
    /// ones the header says they are.
    fn row(&self, at: &str) -> Vec<u64> {
        let (p, c, s) = (&self.predicted, &self.committed, &self.state);
        let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&[self.longitudinal.0, self.longitudinal.1]),
            bits(&[p.fx_n, p.dfx_domega]),
            "predict_longitudinal is not predict's (fx_n, dfx_domega) at {at}"
        );
        assert_eq!(
            bits(&[c.dfx_domega, c.alpha_rad]),
            bits(&[0.0, p.alpha_rad]),
            "the committed dfx_domega is not 0 or its alpha_rad not the predicted one at {at}"
        );
        bits(&[
            p.fx_n,
            p.fy_n,
            p.kappa,
            p.alpha_rad,
            p.dfx_domega,
            c.fx_n,
            c.fy_n,
            c.kappa,
            s.deflection_x_m,
            s.deflection_y_m,
        ])
    }
}

/// A grid point of the contact, as the evaluation sees it.
struct ContactPoint<'a> {
    model: &'a TireModel,
    state: TireState,
    /// The input at the old spin.
    input: ContactInput,
    dt_s: f64,
    /// The spin of the commit.
    omega_new: f64,
    /// The grid point in words, for messages.
    at: &'a str,
}

/// One line of the golden file (the comments aside).
#[derive(Debug)]
enum Line {
    /// The inputs the rows below share, as the file has them.
    Block(String),
    /// One grid point's outputs.
    Row {
        /// The grid point's own inputs, for messages (not in the file).
        at: String,
        columns: &'static [&'static str],
        bits: Vec<u64>,
    },
}

/// The golden file's lines as the live code gives them, over the grid of the header.
fn live_lines() -> Vec<Line> {
    // the contact prepared at the previous grid point, which `prepare_into` writes over
    let mut kept = PreparedContact::default();
    let mut lines = Vec::new();
    for (name, c) in coefficient_sets() {
        let m = TireModel::new(c.clone());
        let fnomin = c.fnomin_n;
        for load in LOADS {
            let fz = load * fnomin;
            for vx in SPEEDS_MPS {
                for (vy, camber) in SIDE_SLIPS {
                    lines.push(Line::Block(format!(
                        "contact {name} fz {fz} vx {vx} vy {vy} camber {camber}"
                    )));
                    for kappa in SLIP_RATIOS {
                        for mu in ROAD_FRICTION {
                            for (u, v) in DEFLECTIONS_M {
                                let speed = vx.abs().max(0.5);
                                let omega = (vx + speed * kappa) / RE;
                                let at = format!(
                                    "{name}: fz {fz} vx {vx} vy {vy} camber {camber} kappa \
                                     {kappa} mu {mu} deflection {u} {v}"
                                );
                                let point = ContactPoint {
                                    model: &m,
                                    state: TireState {
                                        deflection_x_m: u,
                                        deflection_y_m: v,
                                    },
                                    input: ContactInput {
                                        fz_n: fz,
                                        vx_mps: vx,
                                        vy_mps: vy,
                                        omega_radps: omega,
                                        effective_radius_m: RE,
                                        camber_rad: camber,
                                        friction_scale: mu,
                                    },
                                    dt_s: DT,
                                    omega_new: omega * 1.01 + 0.3,
                                    at: &at,
                                };
                                let bits = live_tick(&point, &mut kept).row(&at);
                                lines.push(Line::Row {
                                    at,
                                    columns: &CONTACT_COLUMNS,
                                    bits,
                                });
                            }
                        }
                    }
                }
            }
        }
        // a spin that is not a number
        let (fz, vx, vy, (u, v)) = (0.8 * fnomin, 12.0, 0.2, (0.01, 0.0));
        lines.push(Line::Block(format!(
            "nan-spin {name} fz {fz} vx {vx} vy {vy} deflection {u} {v}"
        )));
        let at = format!("{name}: fz {fz} vx {vx} vy {vy} deflection {u} {v}, spin NaN");
        let point = ContactPoint {
            model: &m,
            state: TireState {
                deflection_x_m: u,
                deflection_y_m: v,
            },
            input: ContactInput {
                fz_n: fz,
                vx_mps: vx,
                vy_mps: vy,
                omega_radps: f64::NAN,
                effective_radius_m: RE,
                camber_rad: 0.0,
                friction_scale: 1.0,
            },
            dt_s: DT,
            omega_new: f64::NAN,
            at: &at,
        };
        let bits = live_tick(&point, &mut kept).row(&at);
        lines.push(Line::Row {
            at,
            columns: &CONTACT_COLUMNS,
            bits,
        });
        // the steady-state Magic Formula itself, shifts faded and not
        for load in MF_LOADS {
            let fz = load * fnomin;
            lines.push(Line::Block(format!("mf {name} fz {fz}")));
            for kappa in MF_SLIP_RATIOS {
                for alpha in MF_SLIP_ANGLES_RAD {
                    for gamma in MF_CAMBERS_RAD {
                        for shift in MF_SHIFT_SCALES {
                            let f = combined_forces_scaled(&c, fz, kappa, alpha, gamma, shift);
                            let bits = [
                                f.fx_n,
                                f.fy_n,
                                f.fx0_n,
                                f.fy0_n,
                                f.mu_x,
                                f.mu_y,
                                f.kx_n,
                                f.ky_n_per_rad,
                                f.gxa,
                                f.gyk,
                                f.svyk_n,
                            ]
                            .map(f64::to_bits)
                            .to_vec();
                            lines.push(Line::Row {
                                at: format!(
                                    "{name}: fz {fz} kappa {kappa} alpha {alpha} gamma {gamma} \
                                     shift {shift}"
                                ),
                                columns: &MF_COLUMNS,
                                bits,
                            });
                        }
                    }
                }
            }
        }
    }
    lines
}

/// The live code's tick at `point`, through every path a caller has: `prepare`, `prepare_into`
/// into `kept` (the contact of the previous point: what it held must not matter) and the
/// model's one-call `predict` and `commit`, which must all give the same numbers.
fn live_tick(point: &ContactPoint, kept: &mut PreparedContact) -> Tick {
    let (m, state, inp, dt) = (point.model, point.state, point.input, point.dt_s);
    let omega = inp.omega_radps;
    let tick_of = |p: &PreparedContact| {
        let mut s = state;
        let committed = p.commit(point.omega_new, &mut s);
        Tick {
            predicted: p.predict(omega),
            longitudinal: p.predict_longitudinal(omega),
            committed,
            state: s,
        }
    };
    let tick = tick_of(&m.prepare(&state, &inp, dt));
    m.prepare_into(&state, &inp, dt, kept);
    assert_eq!(
        tick_of(kept).bits(),
        tick.bits(),
        "prepare_into does not give prepare's numbers at {}",
        point.at
    );
    let mut s = state;
    let at_new = ContactInput {
        omega_radps: point.omega_new,
        ..inp
    };
    let committed = m.commit(&mut s, &at_new, dt);
    let one_call = Tick {
        predicted: m.predict(&state, &inp, dt),
        committed,
        state: s,
        ..tick
    };
    assert_eq!(
        one_call.bits(),
        tick.bits(),
        "TireModel::predict and commit do not give the prepared contact's numbers at {}",
        point.at
    );
    tick
}

/// One f64 bit pattern as the file writes it.
fn hex(bits: u64) -> String {
    if bits == 0 {
        "0".to_string()
    } else {
        format!("{bits:016x}")
    }
}

/// The whole golden file of these lines.
fn golden_text(lines: &[Line]) -> String {
    let mut text = header();
    for line in lines {
        match line {
            Line::Block(inputs) => {
                text.push('\n');
                text.push_str(inputs);
            }
            Line::Row { bits, .. } => {
                text.push('\n');
                let words: Vec<String> = bits.iter().map(|&b| hex(b)).collect();
                text.push_str(&words.join(" "));
            }
        }
    }
    text.push('\n');
    text
}

/// Compares the golden file's `text` with `lines`: the number of rows, all equal, or the first
/// difference in words.
fn compare(text: &str, lines: &[Line]) -> Result<usize, String> {
    let mut file = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let mut block = "";
    let mut rows = 0;
    for line in lines {
        let Some((index, got)) = file.next() else {
            return Err(format!(
                "{GOLDEN_FILE} ends before the grid does (after {rows} rows)"
            ));
        };
        let number = index + 1;
        match line {
            Line::Block(inputs) => {
                if got != inputs {
                    return Err(format!(
                        "{GOLDEN_FILE}:{number}: the file's grid is not the test's: the file has \
                         `{got}`, the test `{inputs}`"
                    ));
                }
                block = got;
            }
            Line::Row { at, columns, bits } => {
                let words: Vec<&str> = got.split_whitespace().collect();
                if words.len() != bits.len() {
                    return Err(format!(
                        "{GOLDEN_FILE}:{number} ({block}): {} numbers, the test has {} at {at}",
                        words.len(),
                        bits.len()
                    ));
                }
                for ((word, &live), column) in words.iter().zip(bits).zip(columns.iter()) {
                    let want = u64::from_str_radix(word, 16).map_err(|e| {
                        format!("{GOLDEN_FILE}:{number}: `{word}` is not a bit pattern: {e}")
                    })?;
                    if want != live {
                        return Err(format!(
                            "{GOLDEN_FILE}:{number}: {column} at {at}: the live code gives {:e} \
                             ({}), the golden file {:e} ({word}); after a deliberate change of \
                             the physics regenerate it with `{REGENERATE_COMMAND}`",
                            f64::from_bits(live),
                            hex(live),
                            f64::from_bits(want),
                        ));
                    }
                }
                rows += 1;
            }
        }
    }
    if let Some((index, extra)) = file.next() {
        return Err(format!(
            "{GOLDEN_FILE}:{}: the file goes on after the grid: `{extra}`",
            index + 1
        ));
    }
    Ok(rows)
}

/// The number of rows of the grid.
const ROWS: usize = 3
    * (LOADS.len()
        * SPEEDS_MPS.len()
        * SIDE_SLIPS.len()
        * SLIP_RATIOS.len()
        * ROAD_FRICTION.len()
        * DEFLECTIONS_M.len()
        + 1
        + MF_LOADS.len()
            * MF_SLIP_RATIOS.len()
            * MF_SLIP_ANGLES_RAD.len()
            * MF_CAMBERS_RAD.len()
            * MF_SHIFT_SCALES.len());

/// The live contact gives the golden file's numbers bit for bit: one wheel's tick (one `prepare`,
/// or `prepare_into` a contact prepared before, then `predict_longitudinal` and `predict` at the
/// old spin, `commit` at the new one; and `TireModel::predict` / `commit`) over loads (none,
/// below the relaxation floor, light to heavy), speeds (reversing, standstill, below VXLOW,
/// rolling), slip angles, slip ratios on both sides of the peaks, cambers, road friction scales
/// (dry, wet, ice, none), carcass states inside and outside the low-speed caps and three
/// coefficient sets, and `combined_forces_scaled` over a grid of slips, cambers and shift scales.
/// The numbers pin the contact's outputs (see the module documentation); with
/// `TVDSIM_REGENERATE_GOLDEN=1` the test writes the live code's numbers into the file instead.
#[test]
fn the_contact_gives_the_golden_numbers_bit_for_bit() {
    let lines = live_lines();
    if std::env::var_os(REGENERATE_VAR).is_some_and(|v| v == "1") {
        let path = std::path::Path::new(GOLDEN_FILE);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, golden_text(&lines)).unwrap();
        eprintln!("{REGENERATE_VAR}=1: wrote {} rows into {GOLDEN_FILE}", ROWS);
        return;
    }
    let text = std::fs::read_to_string(GOLDEN_FILE)
        .unwrap_or_else(|e| panic!("{GOLDEN_FILE}: {e}; write it with `{REGENERATE_COMMAND}`"));
    match compare(&text, &lines) {
        Ok(rows) => assert_eq!(rows, ROWS),
        Err(e) => panic!("{e}"),
    }
}

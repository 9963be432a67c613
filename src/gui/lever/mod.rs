//! The live lever diagrams (the signature view), drawn with egui's painter.
//!
//! Ravigneaux lever: members at their lever positions (carrier 0, ring 1, large sun -i_sl, small
//! sun +i_ss), each at its live speed; since every member's speed is `w_c + x (w_r - w_c)` the
//! points lie on one straight line, drawn through them. Each member is tagged with its role (IN,
//! W1, B1, B2) and each brake with its state color and a torque arrow. Beside it the differential's
//! three-node lever (W1, carrier, W2).

use bevy_egui::egui::{self, Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Vec2};

mod layout;

use layout::{DOT_RADIUS_PX, NUMBER_OFFSET_PX, clamp_into, layout_lever, torque_arrow};

use super::palette;
use crate::driveline::{Driveline, DrivelineSpec, Member, RavConfig, RavRatios, SlipState};

fn state_color(s: SlipState) -> Color32 {
    palette::slip_state(s).egui()
}

/// One node on a lever: position, speed, labels, and an optional actuator (state, torque).
struct Node {
    x: f64,
    speed: f64,
    name: String,
    role: String,
    actuator: Option<(SlipState, f64)>,
}

/// The state and torque of actuator `a`, for a node that has one.
fn actuator_of(d: &Driveline, a: Option<usize>) -> Option<(SlipState, f64)> {
    a.and_then(|a| d.actuator(a))
        .map(|f| (f.state, f.torque_nm))
}

fn speed_of(d: &Driveline, shaft: &str) -> f64 {
    d.network
        .shaft_by_name(shaft)
        .map_or(0.0, |s| d.speeds_radps[s.0])
}

fn rav_nodes(d: &Driveline, cfg: &RavConfig, ratios: &RavRatios) -> Vec<Node> {
    Member::ALL
        .iter()
        .map(|&m| {
            let (role, shaft, actuator) = if m == cfg.input {
                ("IN", "in", None)
            } else if m == cfg.w1 {
                ("W1", "w1", None)
            } else if m == cfg.b1 {
                ("B1", "b1", Some(0))
            } else {
                ("B2", "b2", Some(1))
            };
            Node {
                x: ratios.lever_position(m),
                speed: speed_of(d, shaft),
                name: m.code().to_string(),
                role: role.to_string(),
                actuator: actuator_of(d, actuator),
            }
        })
        .collect()
}

fn diff_nodes(d: &Driveline) -> Vec<Node> {
    [
        (-1.0, "w1", "W1"),
        (0.0, "in", "carrier"),
        (1.0, "w2", "W2"),
    ]
    .into_iter()
    .map(|(x, shaft, name)| Node {
        x,
        speed: speed_of(d, shaft),
        name: name.to_string(),
        role: String::new(),
        actuator: None,
    })
    .collect()
}

/// Font of the member names under a lever.
fn name_font() -> FontId {
    FontId::proportional(12.0)
}

/// Font of the live speed beside each member's dot.
fn number_font() -> FontId {
    FontId::monospace(11.0)
}

/// Font of a lever's title.
fn title_font() -> FontId {
    FontId::proportional(13.0)
}

/// A member's name as printed under its lever line.
fn name_text(n: &Node) -> String {
    if n.role.is_empty() {
        n.name.clone()
    } else {
        format!("{} {}", n.name, n.role)
    }
}

/// A member's live speed as printed beside its dot (rad/s).
fn number_text(n: &Node) -> String {
    format!("{:.1}", n.speed)
}

/// Draws one lever in `rect` as [`layout_lever`] places it.
fn draw_lever(ui: &mut egui::Ui, rect: Rect, title: &str, nodes: &[Node], lo: f64, hi: f64) {
    let painter = ui.painter_at(rect);
    let mut measure = |text: &str, font: FontId| {
        painter
            .layout_no_wrap(text.to_string(), font, Color32::WHITE)
            .size()
    };
    let layout = layout_lever(rect, title, nodes, (lo, hi), &mut measure);
    let inner = layout.inner;
    painter.rect_filled(rect, 4.0, Color32::from_gray(28));
    painter.text(
        layout.title.min,
        Align2::LEFT_TOP,
        title,
        title_font(),
        Color32::WHITE,
    );
    let py = |w: f64| inner.bottom() - ((w - lo) / (hi - lo).max(1e-9)) as f32 * inner.height();
    // zero-speed axis and the lever line through the outermost nodes (all nodes lie on it)
    painter.line_segment(
        [
            Pos2::new(inner.left(), py(0.0)),
            Pos2::new(inner.right(), py(0.0)),
        ],
        Stroke::new(1.0, Color32::from_gray(80)),
    );
    let (first, last) = (
        (0..nodes.len()).min_by(|&a, &b| nodes[a].x.total_cmp(&nodes[b].x)),
        (0..nodes.len()).max_by(|&a, &b| nodes[a].x.total_cmp(&nodes[b].x)),
    );
    if let (Some(a), Some(b)) = (first, last) {
        painter.line_segment(
            [layout.dots[a], layout.dots[b]],
            Stroke::new(3.0, Color32::from_rgb(90, 170, 255)),
        );
    }
    let hover = ui.input(|i| i.pointer.hover_pos());
    let leader = Stroke::new(1.0, Color32::from_gray(110));
    // Every line and dot first, every text after, so no line is drawn over a label.
    for line in &layout.member_lines {
        painter.line_segment(
            [line.center_top(), line.center_bottom()],
            Stroke::new(1.0, Color32::from_gray(55)),
        );
    }
    for (k, n) in nodes.iter().enumerate() {
        let p = layout.dots[k];
        let color = n.actuator.map_or(Color32::WHITE, |(s, _)| state_color(s));
        painter.circle_filled(p, DOT_RADIUS_PX, color);
        if let Some(v) = torque_arrow(n) {
            painter.arrow(p, v, Stroke::new(2.0, color));
        }
    }
    for (k, n) in nodes.iter().enumerate() {
        let p = layout.dots[k];
        // a name moved off its member (a lower row, or pushed in from the edge) hangs from the
        // member's line by a leader
        let name = layout.names[k];
        if name.top() > inner.bottom() + 6.0 || (name.center().x - p.x).abs() > name.width() / 2.0 {
            painter.line_segment([Pos2::new(p.x, inner.bottom()), name.center_top()], leader);
        }
        painter.text(
            name.min,
            Align2::LEFT_TOP,
            name_text(n),
            name_font(),
            Color32::LIGHT_GRAY,
        );
        let number = layout.numbers[k];
        let near = number.distance_to_pos(p) <= NUMBER_OFFSET_PX * 1.5;
        if !near {
            painter.line_segment(
                [
                    p,
                    clamp_into(Rect::from_center_size(p, Vec2::ZERO), number).min,
                ],
                leader,
            );
        }
        painter.text(
            number.min,
            Align2::LEFT_TOP,
            number_text(n),
            number_font(),
            Color32::WHITE,
        );
        if hover.is_some_and(|h| h.distance(p) < 10.0) {
            let mut text = format!(
                "{} {}\nlever position {:+.3}\nspeed {:.3} rad/s",
                n.name, n.role, n.x, n.speed
            );
            if let Some((s, t)) = n.actuator {
                text.push_str(&format!("\n{} , torque {t:.1} N m", s.label()));
            }
            painter.text(
                p + Vec2::new(10.0, 10.0),
                Align2::LEFT_TOP,
                text,
                FontId::monospace(11.0),
                Color32::YELLOW,
            );
        }
    }
}

/// STC-TVD: each simple planetary set's lever (carrier 0, ring 1, sun -z) with its braked sun.
fn stc_levers(d: &Driveline) -> Vec<(String, Vec<Node>)> {
    let z = match &d.spec {
        DrivelineSpec::StcTvd(p) => p.ring_sun_ratio,
        _ => return Vec::new(),
    };
    // PG1: carrier on IN, ring on W1, sun s1 (B1); PG2: carrier on IN, ring on W2, sun s2 (B2)
    [("PG1", "in", "w1", "s1", 0), ("PG2", "in", "w2", "s2", 1)]
        .into_iter()
        .map(|(name, carrier, ring, sun, brake)| {
            let node = |x, shaft: &str, label: &str, actuator: Option<usize>| Node {
                x,
                speed: speed_of(d, shaft),
                name: label.to_string(),
                role: String::new(),
                actuator: actuator_of(d, actuator),
            };
            let role = |s: &str| match s {
                "in" => "IN",
                "w1" => "W1",
                _ => "W2",
            };
            (
                format!("{name} lever (z = {z})"),
                vec![
                    node(-z, sun, &format!("sun B{}", brake + 1), Some(brake)),
                    node(0.0, carrier, &format!("c {}", role(carrier)), None),
                    node(1.0, ring, &format!("r {}", role(ring)), None),
                ],
            )
        })
        .collect()
}

/// SPC-TVD: both clutch drums and the carrier on a ratio axis (drum speed = ratio x carrier
/// speed, so they lie on one line through zero), with W1 at its own speed ratio: each clutch's slip
/// is the gap between W1 and its drum.
fn spc_lever(d: &Driveline) -> Vec<Node> {
    let DrivelineSpec::SpcTvd(p) = &d.spec else {
        return Vec::new();
    };
    let w_in = speed_of(d, "in");
    let w1 = speed_of(d, "w1");
    let ratio_w1 = if w_in.abs() > 1e-6 { w1 / w_in } else { 1.0 };
    let node = |x, speed, name: &str, actuator: Option<usize>| Node {
        x,
        speed,
        name: name.to_string(),
        role: String::new(),
        actuator: actuator_of(d, actuator),
    };
    vec![
        node(0.0, 0.0, "0", None),
        node(p.ratio_slow, speed_of(d, "d2"), "C2 drum", Some(1)),
        node(1.0, w_in, "carrier", None),
        node(ratio_w1, w1, "W1", None),
        node(p.ratio_fast, speed_of(d, "d1"), "C1 drum", Some(0)),
    ]
}

/// The levers drawn for `d`, each with its title: the driveline's own lever(s) (Ravigneaux,
/// the STC-TVD's two planetary sets, or the SPC-TVD's clutch drums), then the differential's.
fn levers_of(d: &Driveline) -> Vec<(String, Vec<Node>)> {
    let mut levers = match &d.spec {
        DrivelineSpec::RavTvd(p) => d
            .rav_config
            .as_ref()
            .map(|cfg| {
                vec![(
                    format!("Ravigneaux lever, configuration {}", cfg.no),
                    rav_nodes(d, cfg, &p.ratios),
                )]
            })
            .unwrap_or_default(),
        DrivelineSpec::StcTvd(_) => stc_levers(d),
        DrivelineSpec::SpcTvd(_) => vec![("clutch drums, ratio axis".to_string(), spc_lever(d))],
        _ => Vec::new(),
    };
    let title = if levers.is_empty() {
        format!("{} differential lever", d.kind())
    } else {
        "differential".to_string()
    };
    levers.push((title, diff_nodes(d)));
    levers
}

/// The speed range `(lo, hi)` every lever of the panel shares (rad/s): all members' speeds and
/// zero, with a tenth of the span added at both ends.
fn shared_range(levers: &[(String, Vec<Node>)]) -> (f64, f64) {
    let (lo, hi) = levers
        .iter()
        .flat_map(|(_, nodes)| nodes)
        .fold((0.0f64, 1.0f64), |(a, b), n| {
            (a.min(n.speed), b.max(n.speed))
        });
    let pad = 0.1 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Height of the lever panel (px).
const PANEL_HEIGHT_PX: f32 = 240.0;

/// The rects of `count` levers in `rect`: the driveline's own levers share the left two thirds,
/// the differential (the last) takes the rest; a lone differential lever takes it all.
fn lever_rects(rect: Rect, count: usize) -> Vec<Rect> {
    if count <= 1 {
        return vec![rect];
    }
    let split = rect.left() + rect.width() * 0.66;
    let each = (split - rect.left()) / (count - 1) as f32;
    (0..count - 1)
        .map(|k| {
            let left = rect.left() + k as f32 * each;
            Rect::from_min_max(
                Pos2::new(left, rect.top()),
                Pos2::new(left + each - 4.0, rect.bottom()),
            )
        })
        .chain(std::iter::once(Rect::from_min_max(
            Pos2::new(split + 4.0, rect.top()),
            rect.max,
        )))
        .collect()
}

/// The lever panel for any driveline: the Ravigneaux lever (Rav-TVD), the planetary levers
/// (STC-TVD) or the clutch-drum lever (SPC-TVD), beside the differential lever.
pub fn lever_panel(ui: &mut egui::Ui, d: &Driveline) {
    let levers = levers_of(d);
    let (lo, hi) = shared_range(&levers);
    let width = ui.available_width();
    let (rect, _) = ui.allocate_exact_size(Vec2::new(width, PANEL_HEIGHT_PX), Sense::hover());
    for ((title, nodes), r) in levers.iter().zip(lever_rects(rect, levers.len())) {
        draw_lever(ui, r, title, nodes, lo, hi);
    }
    // the other TVDs: each actuator's state, torque and relative speed
    for (a, act) in d.actuators.iter().enumerate() {
        if let Some(f) = d.actuator(a) {
            ui.colored_label(
                state_color(f.state),
                format!(
                    "{}: {} {:>7.1} N m, slip {:>7.2} rad/s, force {:>6.0} N",
                    act.name,
                    f.state.label(),
                    f.torque_nm,
                    f.relative_speed(&d.speeds_radps),
                    f.force_n
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driveline::{DrivelineKind, PAPER_WHEEL_INERTIA_KGM2, RavTvdParams};

    /// Every driveline the panel draws: SA, OD, SPC-TVD, STC-TVD and the Rav-TVD in each of the
    /// paper's twelve configurations.
    fn every_driveline() -> Vec<Driveline> {
        let mut specs: Vec<DrivelineSpec> = DrivelineKind::ALL
            .iter()
            .map(|&k| DrivelineSpec::default_for(k))
            .collect();
        specs.extend((1..=RavConfig::COUNT).map(|config| {
            DrivelineSpec::RavTvd(RavTvdParams {
                config,
                ..RavTvdParams::default()
            })
        }));
        specs
            .iter()
            .map(|s| {
                s.build(PAPER_WHEEL_INERTIA_KGM2)
                    .expect("default drivelines build")
            })
            .collect()
    }

    /// The states the panel shows: standing (every member at zero: the numbers all on one
    /// line), rolling straight at 55 rad/s (60 km/h: every member of a Ravigneaux set at one
    /// speed), and a turn (the wheels 6 % apart, the other members where rolling put them).
    fn states(d: &Driveline) -> Vec<Driveline> {
        let mut standing = d.clone();
        standing.set_rolling_speed(0.0);
        let mut rolling = d.clone();
        rolling.set_rolling_speed(55.0);
        let mut turning = rolling.clone();
        for (shaft, factor) in [("w1", 0.97), ("w2", 1.03)] {
            if let Some(s) = turning.network.shaft_by_name(shaft) {
                turning.speeds_radps[s.0] *= factor;
            }
        }
        vec![standing, rolling, turning]
    }

    /// egui's own fonts, as the window has them (the default font set, 1 pixel per point).
    fn measure_with_egui() -> impl FnMut(&str, FontId) -> Vec2 {
        let ctx = egui::Context::default();
        let _ = ctx.run_ui(egui::RawInput::default(), |_| {});
        move |text: &str, font: FontId| {
            ctx.fonts_mut(|f| {
                f.layout_no_wrap(text.to_string(), font, Color32::WHITE)
                    .size()
            })
        }
    }

    /// The lever panel at 1280x720: the left panel's default 560 px less its margins (545 px),
    /// and narrower (420 px) should the window give it less.
    const PANEL_WIDTHS_PX: [f32; 2] = [545.0, 420.0];

    #[test]
    fn no_lever_label_overlaps_another_or_leaves_its_panel_for_any_driveline() {
        let mut measure = measure_with_egui();
        let mut checked = 0;
        for d in every_driveline() {
            for state in states(&d) {
                let levers = levers_of(&state);
                let range = shared_range(&levers);
                for width in PANEL_WIDTHS_PX {
                    let panel = Rect::from_min_size(Pos2::ZERO, Vec2::new(width, PANEL_HEIGHT_PX));
                    for ((title, nodes), rect) in
                        levers.iter().zip(lever_rects(panel, levers.len()))
                    {
                        let layout = layout_lever(rect, title, nodes, range, &mut measure);
                        let boxes: Vec<Rect> = layout.text_boxes().collect();
                        let texts: Vec<String> = std::iter::once(title.clone())
                            .chain(nodes.iter().map(name_text))
                            .chain(nodes.iter().map(number_text))
                            .collect();
                        let what = format!("{} lever '{title}' at {width} px", d.kind());
                        for (i, a) in boxes.iter().enumerate() {
                            assert!(
                                rect.contains_rect(*a),
                                "{what}: '{}' at {a:?} leaves the panel {rect:?}",
                                texts[i]
                            );
                            for (j, b) in boxes.iter().enumerate().skip(i + 1) {
                                assert!(
                                    !a.intersects(*b),
                                    "{what}: '{}' at {a:?} overlaps '{}' at {b:?}",
                                    texts[i],
                                    texts[j]
                                );
                            }
                        }
                        // no line runs through a number
                        for (k, number) in layout.numbers.iter().enumerate() {
                            for line in layout.member_lines.iter().chain(&layout.arrows) {
                                assert!(
                                    !number.intersects(*line),
                                    "{what}: a line at {line:?} runs through '{}' at {number:?}",
                                    number_text(&nodes[k])
                                );
                            }
                        }
                        // the lever itself keeps a usable height between the numbers and names
                        assert!(layout.inner.height() > 60.0, "{what}: {:?}", layout.inner);
                        for p in &layout.dots {
                            assert!(layout.inner.expand(0.5).contains(*p), "{what}: dot {p:?}");
                        }
                        checked += 1;
                    }
                }
            }
        }
        // 18 drivelines (SA and OD one lever, SPC and the 13 Rav-TVDs, the default among them,
        // two, STC three), 3 states,
        // 2 widths
        assert_eq!(checked, (2 + 2 + 3 + 13 * 2) * 3 * 2);
    }
}
